// Tailor's viewer: the page `tailor view` writes. It reads the page's data
// block (#tailor-data: meshes and labels as base64 typed arrays, cycles,
// PD-graph, search steps, map distortion), draws the surfaces with three.js
// and the PD-graph with d3-force, and links both: clicking a pants or a
// cycle highlights it everywhere. window.tailorViewer exposes the state and a
// few actions for headless rendering and the browser tests.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { forceSimulation, forceLink, forceManyBody, forceCenter, forceCollide } from 'd3-force';

// ---- data ----

// Base64 to a typed array: the browser's native decoder where it has one
// (Uint8Array.fromBase64), else atob.
function base64Bytes(b64) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(b64);
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

// Large buffers come gzipped ("gz:" + base64): inflated once, before the
// page is built, by the browser's DecompressionStream.
async function inflateBuffers(node) {
  const jobs = [];
  const visit = (obj) => {
    for (const key of Object.keys(obj)) {
      const v = obj[key];
      if (typeof v === 'string' && v.startsWith('gz:')) {
        const stream = new Blob([base64Bytes(v.slice(3))]).stream().pipeThrough(new DecompressionStream('gzip'));
        jobs.push(new Response(stream).arrayBuffer().then((buf) => { obj[key] = new Uint8Array(buf); }));
      } else if (v && typeof v === 'object') {
        visit(v);
      }
    }
  };
  visit(node);
  await Promise.all(jobs);
}

function decode(b64, Type) {
  if (!b64) return new Type(0);
  let bytes;
  if (b64 instanceof Uint8Array) {
    bytes = b64;
  } else if (typeof Uint8Array.fromBase64 === 'function') {
    bytes = Uint8Array.fromBase64(b64);
  } else {
    const bin = atob(b64);
    bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  }
  return new Type(bytes.buffer, bytes.byteOffset, bytes.byteLength / Type.BYTES_PER_ELEMENT);
}

// Seconds per phase of the load (the first: from navigation to this script).
const timings = { until_script: performance.now() / 1000 };
let phaseStart = performance.now();
function phase(name) {
  const now = performance.now();
  timings[name] = (now - phaseStart) / 1000;
  phaseStart = now;
}
const data = JSON.parse(document.getElementById('tailor-data').textContent);
phase('parse');
await inflateBuffers(data);
phase('inflate');
const api = {
  ready: false,
  errors: [],
  kind: data.kind,
  step: 0,
  highlighted: null, // {type: 'pants'|'cycle', index}
  morph: 0,
};
// api.morph is read by the tests after moving the slider.
window.tailorViewer = api;

// Palette entries are sRGB bytes (the colours of patches.ply); three.js keeps
// colours linear and converts back on output.
const palette = data.palette.map((c) => new THREE.Color().setRGB(c[0] / 255, c[1] / 255, c[2] / 255, THREE.SRGBColorSpace));
const pantsColour = (p) => (p >= 0 && p < palette.length ? palette[p] : new THREE.Color(0.5, 0.5, 0.5));

// ---- scene ----

const viewport = document.getElementById('viewport');
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setClearColor(0xffffff, 1);
viewport.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 1000);
const controls = new OrbitControls(camera, renderer.domElement);
const headLight = new THREE.DirectionalLight(0xffffff, 2.2);
camera.add(headLight);
scene.add(camera);
const ambient = new THREE.AmbientLight(0xffffff, 0.9);
scene.add(ambient);
let lit = true;

// Every surface is centred and scaled to unit radius, then placed side by side.
function frameOf(raw) {
  const n = raw.length / 3;
  const centre = [0, 0, 0];
  for (let i = 0; i < n; ++i) for (let j = 0; j < 3; ++j) centre[j] += raw[3 * i + j] / Math.max(n, 1);
  let radius = 0;
  for (let i = 0; i < n; ++i) {
    const dx = raw[3 * i] - centre[0], dy = raw[3 * i + 1] - centre[1], dz = raw[3 * i + 2] - centre[2];
    radius = Math.max(radius, Math.sqrt(dx * dx + dy * dy + dz * dz));
  }
  return { centre, radius: radius > 0 ? radius : 1 };
}
function normalized(raw, frame, offset) {
  const out = new Float32Array(raw.length);
  for (let i = 0; i < raw.length / 3; ++i) {
    out[3 * i] = (raw[3 * i] - frame.centre[0]) / frame.radius + offset;
    out[3 * i + 1] = (raw[3 * i + 1] - frame.centre[1]) / frame.radius;
    out[3 * i + 2] = (raw[3 * i + 2] - frame.centre[2]) / frame.radius;
  }
  return out;
}
const rawPositions = data.surfaces.map((s) => decode(s.positions, Float32Array));
const frames = rawPositions.map(frameOf);
const surfaces = data.surfaces.map((s, k) => {
  const offset = (k - (data.surfaces.length - 1) / 2) * 2.3;
  const surface = {
    name: s.name,
    positions: normalized(rawPositions[k], frames[k], offset),
    // A morph target (a map's image of every vertex) is in another surface's
    // frame: normalized like that surface, drawn in place of this one.
    target: s.morph_target ? normalized(decode(s.morph_target, Float32Array), frames[s.morph_frame], offset) : null,
    faces: decode(s.faces, Uint32Array),
    facePants: decode(s.face_pants, Int32Array),
    distortion: s.face_distortion ? decode(s.face_distortion, Float32Array) : null,
    cycles: (s.cycles || []).map((c) => ({ vertices: decode(c.vertices, Uint32Array), cost: c.cost })),
    boundaries: (s.boundaries || []).map((b) => ({ vertices: decode(b.vertices, Uint32Array), hole: b.hole })),
    group: new THREE.Group(),
    mesh: null,
    cycleLines: [],
    boundaryLines: null,
  };
  scene.add(surface.group);
  return surface;
});

let colourMode = data.kind === 'map' ? 'distortion' : 'pants'; // 'pants' | 'distortion'

function faceColour(s, f) {
  if (colourMode === 'distortion' && s.distortion) return distortionColour(s.distortion[f]);
  const p = s.facePants[f];
  const c = pantsColour(p);
  if (api.highlighted && api.highlighted.type === 'pants' && api.highlighted.index !== p)
    return c.clone().lerp(new THREE.Color(1, 1, 1), 0.75);
  return c;
}

// Conformal distortion sigma1 / sigma2: blue at 1 (conformal), yellow at 1.5,
// red at 2 or more and for flipped images; grey where unmapped.
function distortionColour(v) {
  if (Number.isNaN(v)) return new THREE.Color(0.6, 0.6, 0.6);
  const t = Math.max(0, Math.min(1, v - 1));
  const stops = [new THREE.Color(0.2, 0.3, 0.8), new THREE.Color(0.95, 0.9, 0.3), new THREE.Color(0.85, 0.1, 0.1)];
  return t < 0.5 ? stops[0].clone().lerp(stops[1], t * 2) : stops[1].clone().lerp(stops[2], (t - 0.5) * 2);
}

function buildMesh(s) {
  if (s.mesh) {
    s.group.remove(s.mesh);
    s.mesh.geometry.dispose();
  }
  const nf = s.faces.length / 3;
  const position = new Float32Array(nf * 9);
  const colour = new Float32Array(nf * 9);
  const src = morphedPositions(s);
  for (let f = 0; f < nf; ++f) {
    const c = faceColour(s, f);
    for (let j = 0; j < 3; ++j) {
      const v = s.faces[3 * f + j];
      position[9 * f + 3 * j] = src[3 * v];
      position[9 * f + 3 * j + 1] = src[3 * v + 1];
      position[9 * f + 3 * j + 2] = src[3 * v + 2];
      colour[9 * f + 3 * j] = c.r;
      colour[9 * f + 3 * j + 1] = c.g;
      colour[9 * f + 3 * j + 2] = c.b;
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(position, 3));
  g.setAttribute('color', new THREE.BufferAttribute(colour, 3));
  g.computeVertexNormals();
  const material = lit
    ? new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide })
    : new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide });
  s.mesh = new THREE.Mesh(g, material);
  s.mesh.userData.surface = s;
  s.group.add(s.mesh);
}

function morphedPositions(s) {
  if (!s.target || api.morph <= 0) return s.positions;
  const out = new Float32Array(s.positions.length);
  const t = api.morph;
  for (let i = 0; i < out.length; ++i) {
    const y = s.target[i];
    out[i] = Number.isFinite(y) ? (1 - t) * s.positions[i] + t * y : s.positions[i]; // unmapped: stays
  }
  return out;
}

function recolour(s) {
  const colour = s.mesh.geometry.getAttribute('color');
  const nf = s.faces.length / 3;
  for (let f = 0; f < nf; ++f) {
    const c = faceColour(s, f);
    for (let j = 0; j < 3; ++j) colour.setXYZ(3 * f + j, c.r, c.g, c.b);
  }
  colour.needsUpdate = true;
}

const lineMaterials = [];
function lineMaterial(colour, width) {
  const m = new LineMaterial({ color: colour, linewidth: width, worldUnits: false });
  m.resolution.set(viewport.clientWidth || 800, viewport.clientHeight || 600);
  lineMaterials.push(m);
  return m;
}

function polylineSegments(s, vertices, closed) {
  const src = morphedPositions(s);
  const out = [];
  const n = vertices.length;
  for (let i = 0; i < (closed ? n : n - 1); ++i) {
    const a = vertices[i], b = vertices[(i + 1) % n];
    out.push(src[3 * a], src[3 * a + 1], src[3 * a + 2], src[3 * b], src[3 * b + 1], src[3 * b + 2]);
  }
  return out;
}

function buildCycles(s, cycles, moved) {
  for (const l of s.cycleLines) {
    s.group.remove(l);
    l.geometry.dispose();
  }
  s.cycleLines = [];
  s.shownCycles = cycles;
  cycles.forEach((c, i) => {
    const g = new LineSegmentsGeometry();
    g.setPositions(polylineSegments(s, c.vertices, true));
    const highlighted = api.highlighted && api.highlighted.type === 'cycle' && api.highlighted.index === i;
    const colour = i === moved ? 0xffb000 : highlighted ? 0xff2060 : 0x202020;
    const line = new LineSegments2(g, lineMaterial(colour, i === moved || highlighted ? 6 : 3.5));
    line.userData = { surface: s, cycle: i, cost: c.cost };
    s.group.add(line);
    s.cycleLines.push(line);
  });
}

function buildBoundaries(s) {
  if (s.boundaryLines) for (const l of s.boundaryLines) s.group.remove(l);
  s.boundaryLines = [];
  for (const b of s.boundaries) {
    const g = new LineSegmentsGeometry();
    g.setPositions(polylineSegments(s, b.vertices, true));
    const line = new LineSegments2(g, lineMaterial(b.hole ? 0xd01010 : 0x1060d0, 3));
    line.userData = { surface: s, boundary: true, hole: b.hole };
    s.group.add(line);
    s.boundaryLines.push(line);
  }
}

function fitCamera(direction) {
  const box = new THREE.Box3();
  for (const s of surfaces) if (s.mesh) box.expandByObject(s.mesh);
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3());
  const radius = 0.5 * size.length();
  const d = (direction || new THREE.Vector3(0, 0, 1)).clone().normalize();
  const distance = radius / Math.sin((camera.fov * Math.PI) / 360);
  camera.position.copy(centre).addScaledVector(d, distance * 0.85);  // the box diagonal over-estimates
  camera.up.set(0, 1, 0);
  if (Math.abs(d.y) > 0.99) camera.up.set(0, 0, -Math.sign(d.y));
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

const views = {
  front: [0, 0, 1], back: [0, 0, -1], left: [-1, 0, 0], right: [1, 0, 0],
  top: [0, 1, 0], bottom: [0, -1, 0], iso: [1, 0.8, 1.2],
};

function resize() {
  const w = viewport.clientWidth || 800, h = viewport.clientHeight || 600;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = '100%';
  renderer.domElement.style.height = '100%';
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  for (const m of lineMaterials) m.resolution.set(w, h);
}
window.addEventListener('resize', resize);

let frameRequested = false;
function requestRender() {
  if (frameRequested) return;
  frameRequested = true;
  requestAnimationFrame(() => {
    frameRequested = false;
    renderer.render(scene, camera);
  });
}
controls.addEventListener('change', requestRender);

// ---- picking and linked highlighting ----

const raycaster = new THREE.Raycaster();
raycaster.params.Line2 = { threshold: 6 };
const tooltip = document.getElementById('tooltip');

function pick(event) {
  const rect = renderer.domElement.getBoundingClientRect();
  const mouse = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1,
    -((event.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(mouse, camera);
  const lines = surfaces.flatMap((s) => s.cycleLines);
  const hitLine = raycaster.intersectObjects(lines, false)[0];
  if (hitLine) return { type: 'cycle', index: hitLine.object.userData.cycle, object: hitLine.object };
  const hit = raycaster.intersectObjects(surfaces.map((s) => s.mesh), false)[0];
  if (hit) {
    const s = hit.object.userData.surface;
    return { type: 'pants', index: s.facePants[hit.faceIndex] };
  }
  return null;
}

renderer.domElement.addEventListener('pointermove', (event) => {
  if (event.buttons) return;
  const p = pick(event);
  if (p && p.type === 'cycle') {
    const cost = p.object.userData.cost;
    tooltip.textContent = `cycle ${p.index}` + (cost !== undefined ? `: cost ${Number(cost).toPrecision(5)}` : '');
  } else if (p) {
    tooltip.textContent = `pants ${p.index}`;
  } else {
    tooltip.textContent = '';
  }
  tooltip.style.left = `${event.clientX + 12}px`;
  tooltip.style.top = `${event.clientY + 12}px`;
  tooltip.style.display = tooltip.textContent ? 'block' : 'none';
});

let downAt = null;
renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!downAt || Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]) > 4) return;
  const p = pick(e);
  highlight(p ? { type: p.type, index: p.index } : null);
});

function highlight(h) {
  api.highlighted = h;
  for (const s of surfaces) recolour(s);
  showStep(api.step, false);
  drawGraphHighlight();
  const info = document.getElementById('selection');
  info.textContent = h ? `${h.type} ${h.index}` : 'click a pants or a cycle';
  requestRender();
}

// ---- PD-graph (d3-force) ----

const graphSvg = document.getElementById('graph');
const svgNs = 'http://www.w3.org/2000/svg';
let graphElements = null;

function drawGraph(graph) {
  while (graphSvg.firstChild) graphSvg.removeChild(graphSvg.firstChild);
  if (!graph) return;
  const w = 320, h = 260;
  graphSvg.setAttribute('viewBox', `0 0 ${w} ${h}`);
  const nodes = Array.from({ length: graph.nodes }, (_, i) => ({ id: i }));
  const links = graph.edges.filter((e) => e.a !== e.b).map((e) => ({ source: e.a, target: e.b, cycle: e.cycle }));
  // A deterministic layout: fixed start positions on a circle, a fixed number of ticks.
  nodes.forEach((n, i) => {
    const a = (2 * Math.PI * i) / Math.max(nodes.length, 1);
    n.x = w / 2 + 80 * Math.cos(a);
    n.y = h / 2 + 80 * Math.sin(a);
  });
  const sim = forceSimulation(nodes)
    .force('link', forceLink(links).distance(60))
    .force('charge', forceManyBody().strength(-160))
    .force('center', forceCenter(w / 2, h / 2))
    .force('collide', forceCollide(16))
    .stop();
  for (let i = 0; i < 300; ++i) sim.tick();
  // Fit into the box.
  const xs = nodes.map((n) => n.x), ys = nodes.map((n) => n.y);
  const minX = Math.min(...xs), maxX = Math.max(...xs), minY = Math.min(...ys), maxY = Math.max(...ys);
  const scale = Math.min((w - 60) / Math.max(maxX - minX, 1), (h - 60) / Math.max(maxY - minY, 1), 1.5);
  for (const n of nodes) {
    n.x = w / 2 + (n.x - (minX + maxX) / 2) * scale;
    n.y = h / 2 + (n.y - (minY + maxY) / 2) * scale;
  }
  graphElements = { nodes: [], edges: [] };
  // Parallel arcs (several cycles between the same two pants, or several
  // self-loops) are bent apart so that each stays visible and clickable.
  const seenPairs = new Map();
  for (const e of graph.edges) {
    const a = nodes[e.a], b = nodes[e.b];
    const key = `${Math.min(e.a, e.b)}-${Math.max(e.a, e.b)}`;
    const rank = seenPairs.get(key) || 0;
    seenPairs.set(key, rank + 1);
    const el = document.createElementNS(svgNs, 'path');
    if (e.a === e.b) {
      const ang = -Math.PI / 2 + rank * 1.3;
      const cx = a.x + 20 * Math.cos(ang), cy = a.y + 20 * Math.sin(ang);
      el.setAttribute('d', `M ${a.x} ${a.y} m ${cx - a.x - 10} ${cy - a.y} a 10 10 0 1 0 20 0 a 10 10 0 1 0 -20 0`);
    } else {
      const bend = rank === 0 ? 0 : (rank % 2 ? 1 : -1) * Math.ceil(rank / 2) * 16;
      const mx = (a.x + b.x) / 2, my = (a.y + b.y) / 2;
      const len = Math.max(Math.hypot(b.x - a.x, b.y - a.y), 1);
      const qx = mx - ((b.y - a.y) / len) * bend * 2, qy = my + ((b.x - a.x) / len) * bend * 2;
      el.setAttribute('d', `M ${a.x} ${a.y} Q ${qx} ${qy} ${b.x} ${b.y}`);
    }
    el.setAttribute('fill', 'none');
    el.setAttribute('class', 'edge');
    el.addEventListener('click', () => highlight({ type: 'cycle', index: e.cycle }));
    const title = document.createElementNS(svgNs, 'title');
    title.textContent = `cycle ${e.cycle}`;
    el.appendChild(title);
    graphSvg.appendChild(el);
    graphElements.edges.push({ el, cycle: e.cycle });
  }
  for (const d of graph.dangling || []) {
    const a = nodes[d.pants];
    const el = document.createElementNS(svgNs, 'line');
    const ang = 0.9 * d.boundary + 0.5;
    el.setAttribute('x1', a.x); el.setAttribute('y1', a.y);
    el.setAttribute('x2', a.x + 24 * Math.cos(ang)); el.setAttribute('y2', a.y + 24 * Math.sin(ang));
    el.setAttribute('class', d.hole ? 'dangling hole' : 'dangling');
    graphSvg.appendChild(el);
  }
  nodes.forEach((n, i) => {
    const el = document.createElementNS(svgNs, 'circle');
    el.setAttribute('cx', n.x); el.setAttribute('cy', n.y); el.setAttribute('r', 10);
    el.setAttribute('fill', `#${pantsColour(i).getHexString()}`);
    el.setAttribute('class', 'node');
    el.addEventListener('click', () => highlight({ type: 'pants', index: i }));
    const title = document.createElementNS(svgNs, 'title');
    title.textContent = `pants ${i}`;
    el.appendChild(title);
    graphSvg.appendChild(el);
    const label = document.createElementNS(svgNs, 'text');
    label.setAttribute('x', n.x); label.setAttribute('y', n.y + 4);
    label.setAttribute('class', 'label');
    label.textContent = i;
    graphSvg.appendChild(label);
    graphElements.nodes.push({ el, pants: i });
  });
  api.graphPositions = nodes.map((n) => [n.x, n.y]);
}

function drawGraphHighlight() {
  if (!graphElements) return;
  const h = api.highlighted;
  for (const n of graphElements.nodes)
    n.el.classList.toggle('selected', !!h && h.type === 'pants' && h.index === n.pants);
  for (const e of graphElements.edges)
    e.el.classList.toggle('selected', !!h && h.type === 'cycle' && h.index === e.cycle);
}

// ---- search: steps, cost curve, candidates ----

const steps = data.search ? data.search.steps : null;
if (steps)
  for (const st of steps)
    for (const s of st.surfaces) {
      s.cycleList = s.cycles.map((c, i) => ({ vertices: decode(c, Uint32Array), cost: s.cycle_costs[i] }));
      s.facePants = s.face_pants ? decode(s.face_pants, Int32Array) : null;
      s.faceList = s.faces ? decode(s.faces, Uint32Array) : null;
    }

function showStep(k, rebuild = true) {
  if (!steps) {
    surfaces.forEach((s) => buildCycles(s, s.cycles, -1));
    return;
  }
  k = Math.max(0, Math.min(steps.length - 1, k));
  api.step = k;
  const st = steps[k];
  surfaces.forEach((s, i) => {
    const ss = st.surfaces[i];
    if (rebuild) {
      // The mesh of step k: its own faces when refinement changed them.
      let faces = null;
      for (let j = k; j >= 0 && !faces; --j) {
        const sj = steps[j].surfaces[i];
        faces = sj.faces_final ? s.baseFaces : sj.faceList;
      }
      s.faces = faces || s.baseFaces;
      s.facePants = ss.facePants || s.baseFacePants;
      buildMesh(s);
    }
    buildCycles(s, ss.cycleList, st.moved_cycle);
  });
  const label = document.getElementById('step-label');
  if (label)
    label.textContent = `step ${st.index}: ${st.move}` + (st.moved_cycle >= 0 ? ` on cycle ${st.moved_cycle}` : '') +
      `, total ${Number(st.total_cost).toPrecision(6)}`;
  const slider = document.getElementById('step');
  if (slider) slider.value = k;
  drawCostCurve();
  drawCandidates();
  requestRender();
}

function drawCostCurve() {
  const svg = document.getElementById('cost');
  if (!svg || !steps) return;
  while (svg.firstChild) svg.removeChild(svg.firstChild);
  const w = 320, h = 120, pad = 24;
  svg.setAttribute('viewBox', `0 0 ${w} ${h}`);
  const costs = steps.map((s) => s.total_cost);
  const lo = Math.min(...costs), hi = Math.max(...costs);
  const x = (i) => pad + (i * (w - 2 * pad)) / Math.max(steps.length - 1, 1);
  const y = (c) => h - pad - ((c - lo) * (h - 2 * pad)) / Math.max(hi - lo, 1e-12);
  const line = document.createElementNS(svgNs, 'polyline');
  line.setAttribute('points', costs.map((c, i) => `${x(i)},${y(c)}`).join(' '));
  line.setAttribute('class', 'curve');
  svg.appendChild(line);
  costs.forEach((c, i) => {
    const dot = document.createElementNS(svgNs, 'circle');
    dot.setAttribute('cx', x(i)); dot.setAttribute('cy', y(c));
    dot.setAttribute('r', i === api.step ? 5 : 2.5);
    dot.setAttribute('class', i === api.step ? 'dot current' : 'dot');
    dot.addEventListener('click', () => showStep(i));
    svg.appendChild(dot);
  });
  const text = (s, tx, ty, anchor) => {
    const t = document.createElementNS(svgNs, 'text');
    t.setAttribute('x', tx); t.setAttribute('y', ty); t.setAttribute('text-anchor', anchor);
    t.setAttribute('class', 'axis');
    t.textContent = s;
    svg.appendChild(t);
  };
  text(hi.toPrecision(5), 2, pad - 6, 'start');
  text(lo.toPrecision(5), 2, h - 6, 'start');
  text(`step ${steps.length - 1}`, w - 2, h - 6, 'end');
}

function drawCandidates() {
  const table = document.getElementById('candidates');
  if (!table || !steps) return;
  const rows = (data.search.candidates || []).filter((c) => c.step === api.step);
  table.replaceChildren(tableRow('th', ['cycle', 'move', 'alt', 'cost', 'outcome']),
    ...rows.map((c) => {
      const tr = tableRow('td', [c.cycle, c.move, c.alternative,
        Number.isFinite(c.cost) ? c.cost.toPrecision(6) : 'failed', c.outcome]);
      tr.className = String(c.outcome);
      return tr;
    }));
  const note = document.getElementById('candidates-note');
  if (note) note.textContent = rows.length ? `${rows.length} candidates evaluated from step ${api.step}` :
    `no candidates were evaluated from step ${api.step}`;
}

// ---- legend and controls ----

// Text from the page's data (names, metrics read from output files) only
// ever enters the DOM as text (textContent), never as markup.
function element(tag, text, className) {
  const el = document.createElement(tag);
  if (text !== undefined) el.textContent = String(text);
  if (className) el.className = className;
  return el;
}

function tableRow(cellTag, cells) {
  const tr = document.createElement('tr');
  for (const c of cells) tr.appendChild(element(cellTag, c));
  return tr;
}

function drawLegend() {
  const legend = document.getElementById('legend');
  const n = Number(data.graph ? data.graph.nodes : palette.length) || 0;
  const parts = [];
  for (let p = 0; p < Math.min(n, 64); ++p) {
    const swatch = element('span', undefined, 'swatch');
    swatch.style.background = `#${pantsColour(p).getHexString()}`;
    parts.push(swatch, document.createTextNode(`${p} `));
  }
  if (n > 64) parts.push(document.createTextNode(`… (${n} pants)`));
  const keys = element('div', undefined, 'keys');
  for (const [kind, label] of [['cycle', 'cycle '], ['moved', 'moved cycle '], ['boundary', 'boundary '], ['hole', 'surgery hole']])
    keys.append(element('span', undefined, `key ${kind}`), label);
  parts.push(keys);
  if (data.map) {
    const ramp = element('div', undefined, 'keys');
    ramp.append('distortion σ1/σ2: ', element('span', undefined, 'ramp'), ' 1 … 2+ (grey: unmapped)');
    parts.push(ramp);
  }
  legend.replaceChildren(...parts);
}

function setup() {
  document.getElementById('title').textContent = data.title;
  for (const s of surfaces) {
    s.baseFaces = s.faces;
    s.baseFacePants = s.facePants;
    if (!steps) buildMesh(s);  // a search page builds the mesh of the step it opens at
    buildBoundaries(s);
  }
  resize();
  drawGraph(data.graph);
  drawLegend();
  const slider = document.getElementById('step');
  const panel = document.getElementById('search-panel');
  if (steps) {
    slider.max = steps.length - 1;
    slider.addEventListener('input', () => showStep(Number(slider.value)));
    panel.style.display = 'block';
    // The page opens at the step `tailor view --step K` asked for (default: the last).
    showStep(Number.isInteger(data.initial_step) && data.initial_step >= 0 ? data.initial_step : steps.length - 1);
  } else {
    panel.style.display = 'none';
    showStep(0);
  }
  const morphPanel = document.getElementById('morph-panel');
  if (surfaces.some((s) => s.target)) {
    morphPanel.style.display = 'block';
    const m = document.getElementById('morph');
    m.addEventListener('input', () => setMorph(Number(m.value) / 100));
  } else {
    morphPanel.style.display = 'none';
  }
  const colourSelect = document.getElementById('colour-mode');
  const mapPanel = document.getElementById('map-panel');
  if (data.map) {
    mapPanel.style.display = 'block';
    const m = data.map;
    const fmt = (x) => (x === undefined || x === null ? '–' : Number(x).toPrecision(4));
    document.getElementById('map-metrics').replaceChildren(...['a_to_b', 'b_to_a'].map((d) =>
      tableRow('td', [d.replace('_to_', ' → '), m[d].metrics.flipped_triangles,
        fmt(m[d].metrics.symmetric_dirichlet), fmt(m[d].metrics.conformal_p95),
        `${fmt(100 * m[d].round_trip_mean)} %`])));
    const pick = document.getElementById('hexagon-pants');
    const img = document.getElementById('hexagons');
    pick.replaceChildren(...m.flattening.map((f) => {
      const option = element('option', `pants ${f.pants}`);
      option.value = String(f.pants);
      return option;
    }));
    const show = () => {
      const f = m.flattening.find((x) => String(x.pants) === pick.value);
      img.src = f ? `data:image/png;base64,${f.png}` : '';
      if (f) highlight({ type: 'pants', index: f.pants });
    };
    pick.addEventListener('change', show);
    if (m.flattening.length) img.src = `data:image/png;base64,${m.flattening[0].png}`;
  } else {
    mapPanel.style.display = 'none';
  }
  if (surfaces.some((s) => s.distortion)) {
    colourSelect.value = colourMode;
    colourSelect.style.display = 'inline';
    colourSelect.addEventListener('change', () => setColourMode(colourSelect.value));
  } else {
    colourSelect.style.display = 'none';
  }
  document.getElementById('reset').addEventListener('click', () => setView('iso'));
  document.getElementById('lighting').addEventListener('change', (e) => setLighting(e.target.checked));
  fitCamera(new THREE.Vector3(...views.iso));
  requestRender();
}

function setView(name) {
  if (!views[name]) throw new Error(`unknown view '${name}' (known: ${Object.keys(views).join(', ')})`);
  fitCamera(new THREE.Vector3(...views[name]));
  renderer.render(scene, camera);
}

function setLighting(on) {
  lit = on;
  for (const s of surfaces) buildMesh(s);
  renderer.render(scene, camera);
}

function setMorph(t) {
  api.morph = t;
  for (const s of surfaces) {
    buildMesh(s);
    buildBoundaries(s);
  }
  showStep(api.step, false);
  renderer.render(scene, camera);
}

function setColourMode(mode) {
  colourMode = mode;
  for (const s of surfaces) recolour(s);
  renderer.render(scene, camera);
}

// Render mode (tailor render): the surfaces alone, filling the window.
function setRenderMode(on) {
  document.body.classList.toggle('render', on);
  resize();
  fitCamera(camera.position.clone().sub(controls.target));
  renderer.render(scene, camera);
}

Object.assign(api, {
  setRenderMode,
  setStep: (k) => { showStep(k); renderer.render(scene, camera); },
  setView,
  setLighting,
  setMorph,
  setColourMode,
  highlight,
  views: Object.keys(views),
  palette: data.palette,
  pantsCount: data.graph ? data.graph.nodes : 0,
  steps: steps ? steps.length : 0,
  hasMorph: surfaces.some((s) => s.target),
  hexagonPants: data.map ? data.map.flattening.map((f) => f.pants) : [],
  // The cycles drawn now, as vertex-id arrays per surface (tests read them back).
  shownCycles: () => surfaces.map((s) => (s.shownCycles || []).map((c) => Array.from(c.vertices))),
  renderNow: () => renderer.render(scene, camera),
  // The drawn meshes' bounding boxes (tests check that the morph moves them).
  drawnExtent: () => surfaces.map((s) => {
    s.mesh.geometry.computeBoundingBox();
    const b = s.mesh.geometry.boundingBox;
    return [b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z].map((x) => Number(x.toFixed(5)));
  }),
});

try {
  phase('decode');
  setup();
  phase('build');
  renderer.render(scene, camera);
  phase('first_frame');
  api.timings = timings;
  api.ready = true;
} catch (e) {
  api.errors.push(String(e && e.stack ? e.stack : e));
  document.getElementById('title').textContent = `viewer error: ${e}`;
  throw e;
}
