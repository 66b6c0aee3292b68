// Browser checks of a Tailor viewer page (used by the tests): opens PAGE.html
// in headless chromium and prints one JSON object: console errors, load time,
// the title, elements that are not the page's own (markup from the data), the
// number of pants, how many pants colours an unlit screenshot shows, and for
// every search step the cycles the page draws after moving the slider.
//   node check.mjs PAGE.html [CHROMIUM]
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { pathToFileURL } from 'node:url';

const [page_path, executable] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: executable || '/usr/bin/chromium',
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox'],
});
const result = { errors: [] };
try {
  const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
  page.on('pageerror', (e) => result.errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') result.errors.push(m.text()); });
  const t0 = Date.now();
  await page.goto(pathToFileURL(page_path).href);
  await page.waitForFunction(() => window.tailorViewer && (window.tailorViewer.ready || window.tailorViewer.errors.length), null, { timeout: 60000 });
  result.load_seconds = (Date.now() - t0) / 1000;
  result.page_timings = await page.evaluate(() => window.tailorViewer.timings);
  result.kind = await page.evaluate(() => window.tailorViewer.kind);
  result.title = await page.evaluate(() => document.getElementById('title').textContent);
  // Text from the data never becomes markup: the page's own two scripts and
  // hexagon picture are its only active or embedded elements.
  result.foreign_elements = await page.evaluate(() =>
    document.querySelectorAll('img:not(#hexagons), iframe, object, embed, svg image').length +
    document.scripts.length - 2);
  result.pants = await page.evaluate(() => window.tailorViewer.pantsCount);
  result.steps = await page.evaluate(() => window.tailorViewer.steps);
  // Colours: unlit, from the front and the back; a pants colour counts when
  // at least 20 pixels show it exactly.
  await page.evaluate(() => { window.tailorViewer.setColourMode('pants'); window.tailorViewer.setLighting(false); });
  const palette = await page.evaluate(() => window.tailorViewer.palette);
  const seen = new Set();
  for (const view of ['front', 'back', 'top', 'bottom', 'left', 'right']) {
    await page.evaluate((v) => window.tailorViewer.setView(v), view);
    const png = PNG.sync.read(await page.locator('#viewport canvas').screenshot());
    // Distinct pixel colours first, then each matched to a palette colour
    // within 3 per channel (the sRGB round trip may round by one).
    const counts = new Map();
    for (let i = 0; i < png.data.length; i += 4) {
      const key = (png.data[i] << 16) | (png.data[i + 1] << 8) | png.data[i + 2];
      counts.set(key, (counts.get(key) || 0) + 1);
    }
    const hits = new Array(palette.length).fill(0);
    for (const [key, count] of counts) {
      const r = key >> 16, g = (key >> 8) & 255, b = key & 255;
      palette.forEach((c, p) => {
        if (Math.abs(c[0] - r) <= 3 && Math.abs(c[1] - g) <= 3 && Math.abs(c[2] - b) <= 3) hits[p] += count;
      });
    }
    hits.forEach((h, p) => { if (h >= 20) seen.add(p); });
  }
  result.pants_colours_seen = seen.size;
  // A map page: the morph slider moves the surfaces (drawn positions change).
  result.has_morph = await page.evaluate(() => window.tailorViewer.hasMorph);
  if (result.has_morph) {
    const before = await page.evaluate(() => window.tailorViewer.drawnExtent());
    await page.evaluate(() => { const el = document.getElementById('morph'); el.value = 100; el.dispatchEvent(new Event('input')); });
    result.morph_moved = JSON.stringify(before) !== JSON.stringify(await page.evaluate(() => window.tailorViewer.drawnExtent()));
    result.morph = await page.evaluate(() => window.tailorViewer.morph);
  }
  result.hexagon_pants = await page.evaluate(() => window.tailorViewer.hexagonPants);
  // Linked highlighting: a click on a PD-graph node selects that pants in
  // both views (the node is marked, the page's state says so).
  const nodes = await page.locator('#graph circle.node').count();
  if (nodes > 0) {
    await page.locator('#graph circle.node').last().click();
    result.clicked_node = await page.evaluate(() => window.tailorViewer.highlighted);
    result.node_marked = await page.locator('#graph circle.node.selected').count();
  }
  result.initial_step = await page.evaluate(() => window.tailorViewer.step);
  result.step_cycles = [];
  for (let k = 0; k < result.steps; ++k) {
    await page.evaluate((s) => { const el = document.getElementById('step'); el.value = s; el.dispatchEvent(new Event('input')); }, k);
    result.step_cycles.push(await page.evaluate(() => ({ step: window.tailorViewer.step, cycles: window.tailorViewer.shownCycles() })));
  }
} catch (e) {
  result.errors.push(`check: ${String(e.message || e).split('\n')[0]}`);
} finally {
  await browser.close();
}
console.log(JSON.stringify(result));
