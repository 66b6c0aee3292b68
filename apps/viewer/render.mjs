// Headless rendering of a Tailor viewer page with Debian's chromium, driven
// by playwright-core (no browser download): `tailor render` calls
//   node render.mjs PAGE.html PREFIX VIEWS WIDTH HEIGHT [CHROMIUM]
// and gets PREFIX_<view>.png per view (comma-separated VIEWS), each written to
// a fresh unique temporary name (created O_CREAT|O_EXCL|O_NOFOLLOW: never an
// existing file or a planted link) and renamed over the PNG (a link there is
// replaced, not written through). Exit 1 with one line on any failure.
import { chromium } from 'playwright-core';
import { closeSync, constants, openSync, renameSync, unlinkSync, writeSync } from 'node:fs';
import { randomBytes } from 'node:crypto';
import { pathToFileURL } from 'node:url';

const [page_path, prefix, view_list, width, height, executable] = process.argv.slice(2);
const fail = (msg) => { console.error(`render: ${msg}`); process.exit(1); };
if (!page_path || !prefix) fail('usage: render.mjs PAGE.html PREFIX VIEWS WIDTH HEIGHT [CHROMIUM]');

// Writes data to `out` through a temporary file of a name nobody else has.
const writeAtomically = (out, data) => {
  const { O_WRONLY, O_CREAT, O_EXCL, O_NOFOLLOW } = constants;
  const tmp = `${out}.tmp.${randomBytes(6).toString('hex')}`;
  const fd = openSync(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0o666);
  try {
    try {
      for (let done = 0; done < data.length;) done += writeSync(fd, data, done);
    } finally {
      closeSync(fd);
    }
    renameSync(tmp, out);
  } catch (e) {
    try { unlinkSync(tmp); } catch { /* already gone */ }
    throw e;
  }
};

const browserArgs = ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox'];

let browser;
try {
  browser = await chromium.launch({ executablePath: executable || '/usr/bin/chromium', args: browserArgs });
  const page = await browser.newPage({ viewport: { width: Number(width), height: Number(height) } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(pathToFileURL(page_path).href);
  await page.waitForFunction(() => window.tailorViewer && (window.tailorViewer.ready || window.tailorViewer.errors.length), null, { timeout: 60000 });
  if (errors.length) fail(`the page reported: ${errors[0]}`);
  await page.evaluate(() => window.tailorViewer.setRenderMode(true));
  for (const view of view_list.split(',')) {
    await page.evaluate((v) => window.tailorViewer.setView(v), view);
    const png = await page.locator('#viewport canvas').screenshot();
    const out = `${prefix}_${view}.png`;
    writeAtomically(out, png);
    console.log(out);
  }
  if (errors.length) fail(`the page reported: ${errors[0]}`);
} catch (e) {
  fail(String(e.message || e).split('\n')[0]);
} finally {
  if (browser) await browser.close();
}
