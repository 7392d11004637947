// The demo page: opens WebGPU through the wasm module, runs a scene, prints what it found.
// State for tests and scripts: document.body.dataset.state is "loading", "running", "done",
// "error", "no-webgpu" or "no-adapter"; #counts and #cpu-counts carry the counts as data-*.
// URL parameters preset the controls: ?scene=folded&triangles=4000&thickness=0.5

import init, { Demo } from './pkg/selvedge_web.js';

const $ = (id) => document.getElementById(id);
const fmt = (n) => n.toLocaleString('en-US');
// Loading the module, opening WebGPU and compiling every stage, shown after the first run.
let setupSeconds = null;

function setState(state) {
  document.body.dataset.state = state;
}

function fail(message, state = 'error') {
  const status = $('status');
  status.textContent = message;
  status.className = 'error';
  setState(state);
}

function presetControls() {
  const q = new URLSearchParams(location.search);
  if (q.has('scene')) $('scene').value = q.get('scene');
  if (q.has('triangles')) $('triangles').value = q.get('triangles');
  if (q.has('thickness')) $('thickness').value = q.get('thickness');
  const show = () => { $('thickness-value').textContent = Number($('thickness').value).toFixed(2); };
  $('thickness').addEventListener('input', show);
  show();
}

function countsTable(r) {
  const row = (name, c) =>
    `<tr><td>${name}</td><td>${fmt(c.pairs)}</td><td>${fmt(c.vertexFace)}</td><td>${fmt(c.edgeEdge)}</td></tr>`;
  return '<table><tr><th>contacts</th><th>pairs</th><th>vertex–face</th><th>edge–edge</th></tr>' +
    row('GPU', r.gpu) + row('CPU (wasm)', r.cpu) + '</table>';
}

function timesTable(r) {
  if (!r.stages) return 'GPU times: timestamps unavailable (the adapter lacks TIMESTAMP_QUERY)';
  const rows = r.stages.map((s) =>
    `<tr><td>${s.phase}</td><td>${s.stage}</td><td>${s.passes}</td><td>${s.ms.toFixed(3)}</td></tr>`);
  return '<table><tr><th>GPU times</th><th>stage</th><th>passes</th><th>ms</th></tr>' + rows.join('') +
    `<tr><th>build</th><th></th><th></th><th>${r.buildGpuMs.toFixed(3)}</th></tr>` +
    `<tr><th>frame</th><th></th><th></th><th>${r.frameGpuMs.toFixed(3)}</th></tr></table>`;
}

function show(r) {
  $('scene-info').textContent =
    `${$('scene').value} cloth: ${fmt(r.triangles)} triangles, ${fmt(r.vertices)} vertices, ` +
    `h = ${r.thicknessRel.toFixed(2)} × median edge ${r.medianEdge.toPrecision(4)} = ${r.thickness.toPrecision(4)}`;
  $('counts-table').innerHTML = countsTable(r);
  for (const [id, c] of [['counts', r.gpu], ['cpu-counts', r.cpu]]) {
    const el = $(id);
    el.dataset.pairs = c.pairs;
    el.dataset.vertexFace = c.vertexFace;
    el.dataset.edgeEdge = c.edgeEdge;
    el.dataset.fingerprint = c.fingerprint;
  }
  const match = $('match');
  match.textContent = r.match
    ? 'GPU and CPU contact sets agree'
    : `GPU and CPU contact sets DIFFER (fingerprints ${r.gpu.fingerprint} vs ${r.cpu.fingerprint})`;
  match.className = r.match ? 'ok' : 'bad';
  match.dataset.match = String(r.match);
  $('times').innerHTML = timesTable(r);
  $('host').textContent =
    `host: scene ${r.sceneMs.toFixed(0)} ms, profiled build + frame ${r.profiledMs.toFixed(0)} ms, ` +
    `detect ${r.detectMs.toFixed(0)} ms, CPU path ${r.cpuMs.toFixed(0)} ms`;
}

async function run(demo) {
  const scene = $('scene').value;
  const triangles = Number.parseInt($('triangles').value, 10);
  const thickness = Number.parseFloat($('thickness').value);
  if (!(triangles >= 2)) {
    fail(`triangles must be a number >= 2, got ${$('triangles').value}`);
    return;
  }
  const status = $('status');
  status.className = '';
  status.textContent = `running: ${scene} cloth, about ${fmt(triangles)} triangles, h = ${thickness} × median edge…`;
  setState('running');
  $('run').disabled = true;
  try {
    const t0 = performance.now();
    const r = await demo.run($('canvas'), scene, triangles, thickness);
    show(r);
    status.textContent = `done in ${((performance.now() - t0) / 1000).toFixed(2)} s` +
      (setupSeconds === null ? '' : ` (after ${setupSeconds.toFixed(1)} s of WebGPU setup and shader compilation)`);
    setupSeconds = null;
    setState('done');
  } catch (e) {
    fail(`error: ${e?.message ?? e}`);
  } finally {
    $('run').disabled = false;
  }
}

async function main() {
  presetControls();
  if (!navigator.gpu) {
    fail('WebGPU is not available in this browser (navigator.gpu is missing). Use a browser with ' +
      'WebGPU enabled: Chrome or Edge 113+, Firefox 141+ on Windows, Safari 26; on Linux, ' +
      'Chromium with --enable-unsafe-webgpu.', 'no-webgpu');
    return;
  }
  $('status').textContent = 'loading the wasm module and compiling the shaders…';
  const t0 = performance.now();
  await init();
  let demo;
  try {
    demo = await Demo.create();
    setupSeconds = (performance.now() - t0) / 1000;
  } catch (e) {
    const message = String(e?.message ?? e);
    fail(message, message.includes('no adapter') ? 'no-adapter' : 'error');
    return;
  }
  $('adapter').textContent = demo.adapter;
  $('run').addEventListener('click', () => run(demo));
  await run(demo);
}

main().catch((e) => fail(`error: ${e?.message ?? e}`));
