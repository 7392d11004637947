// End-to-end test of the demo page: serves examples/web (after `pkg/` is built) on a random
// local port, opens it in headless Chromium (the system's, through playwright-core), waits for
// the page to finish, and reads what it printed from the DOM.
//
//   CHROMIUM=/usr/bin/chromium SCREENSHOT=out/page.png node --test demo.test.mjs
//
// Every wait is bounded; a stuck page fails the test instead of hanging CI.

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { readFile, stat, mkdir } from 'node:fs/promises';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const RUN_TIMEOUT_MS = Number(process.env.E2E_RUN_TIMEOUT_MS ?? 120_000);
const TEST_TIMEOUT_MS = RUN_TIMEOUT_MS + 60_000;
const FINAL_STATES = ['done', 'error', 'no-webgpu', 'no-adapter'];
const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm',
  '.css': 'text/css; charset=utf-8',
  '.png': 'image/png',
  '.json': 'application/json',
  '.ts': 'text/plain; charset=utf-8',
};

let server;
let base;
let browser;

/** A static file server for ROOT on 127.0.0.1 (random free port). */
function serve() {
  return new Promise((resolvePromise, reject) => {
    const s = createServer(async (req, res) => {
      try {
        const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
        const file = normalize(join(ROOT, path === '/' ? 'index.html' : path));
        if (file !== ROOT && !file.startsWith(ROOT + sep)) throw new Error('outside the root');
        if (!(await stat(file)).isFile()) throw new Error('not a file');
        const body = await readFile(file);
        res.writeHead(200, {
          'content-type': MIME[extname(file)] ?? 'application/octet-stream',
          'cache-control': 'no-store',
        });
        res.end(body);
      } catch {
        res.writeHead(404, { 'content-type': 'text/plain' });
        res.end('not found');
      }
    });
    s.on('error', reject);
    s.listen(0, '127.0.0.1', () => resolvePromise(s));
  });
}

before(async () => {
  await stat(join(ROOT, 'pkg', 'selvedge_web_bg.wasm')).catch(() => {
    throw new Error(`${ROOT}/pkg is missing: build the page first (examples/web/build.sh)`);
  });
  server = await serve();
  base = `http://127.0.0.1:${server.address().port}`;
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    timeout: 60_000,
    args: [
      '--no-sandbox',
      '--enable-unsafe-webgpu',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
      '--disable-quic',
    ],
  });
}, { timeout: 90_000 });

after(async () => {
  await browser?.close();
  await new Promise((r) => (server ? server.close(r) : r()));
}, { timeout: 30_000 });

/** A fresh page (own context) that records uncaught errors and console errors. */
async function open(init) {
  const context = await browser.newContext({ viewport: { width: 800, height: 600 } });
  if (init) await context.addInitScript(init);
  const page = await context.newPage();
  const errors = [];
  const consoleErrors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => {
    if (m.type() === 'error') consoleErrors.push(m.text());
  });
  return { context, page, errors, consoleErrors };
}

async function finalState(page, timeout = RUN_TIMEOUT_MS) {
  await page.waitForFunction(
    (states) => states.includes(document.body.dataset.state),
    FINAL_STATES,
    { timeout, polling: 100 },
  );
  return page.evaluate(() => document.body.dataset.state);
}

async function readResult(page) {
  return page.evaluate(() => {
    const counts = (id) => {
      const d = document.getElementById(id).dataset;
      return {
        pairs: Number(d.pairs),
        vertexFace: Number(d.vertexFace),
        edgeEdge: Number(d.edgeEdge),
        fingerprint: d.fingerprint,
      };
    };
    const text = (id) => document.getElementById(id).textContent.trim();
    return {
      status: text('status'),
      adapter: text('adapter'),
      scene: text('scene-info'),
      gpu: counts('counts'),
      cpu: counts('cpu-counts'),
      match: document.getElementById('match').dataset.match,
      times: [...document.querySelectorAll('#times tr')].map((tr) =>
        [...tr.children].map((c) => c.textContent).join(' ')),
      timesText: text('times'),
      host: text('host'),
    };
  });
}

/** Canvas pixels in the vertex–face red and the edge–edge orange. */
async function contactPixels(page) {
  return page.evaluate(() => {
    const c = document.getElementById('canvas');
    const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let red = 0;
    let orange = 0;
    for (let i = 0; i < px.length; i += 4) {
      const [r, g, b] = [px[i], px[i + 1], px[i + 2]];
      if (r > 150 && g < 70 && b < 80) red++;
      if (r > 200 && g > 100 && g < 170 && b < 70) orange++;
    }
    return { red, orange };
  });
}

function report(name, r) {
  console.log(`e2e ${name}: ${r.status}`);
  console.log(`e2e ${name}: adapter ${r.adapter}`);
  console.log(`e2e ${name}: ${r.scene}`);
  console.log(`e2e ${name}: GPU pairs ${r.gpu.pairs}, vertex-face ${r.gpu.vertexFace}, ` +
    `edge-edge ${r.gpu.edgeEdge}; CPU pairs ${r.cpu.pairs}, vertex-face ${r.cpu.vertexFace}, ` +
    `edge-edge ${r.cpu.edgeEdge}; match ${r.match}`);
  for (const row of r.times) console.log(`e2e ${name}: ${row}`);
  if (r.times.length === 0) console.log(`e2e ${name}: ${r.timesText}`);
  console.log(`e2e ${name}: ${r.host}`);
}

test('the demo page finds contacts, GPU and CPU agree, and draws them', { timeout: TEST_TIMEOUT_MS }, async () => {
  const { context, page, errors, consoleErrors } = await open();
  try {
    await page.goto(`${base}/index.html?scene=folded&triangles=4000&thickness=0.5`, {
      timeout: 30_000,
    });
    const state = await finalState(page);
    const r = await readResult(page);
    report('default', r);
    if (process.env.SCREENSHOT) {
      await mkdir(dirname(resolve(process.env.SCREENSHOT)), { recursive: true });
      await page.screenshot({ path: process.env.SCREENSHOT });
      console.log(`e2e default: screenshot ${process.env.SCREENSHOT}`);
    }
    assert.equal(state, 'done', `page state ${state}: ${r.status}`);
    assert.deepEqual(errors, [], 'uncaught page errors');
    assert.ok(r.adapter.length > 0 && r.adapter !== '–', 'adapter printed');
    for (const k of ['pairs', 'vertexFace', 'edgeEdge']) {
      assert.ok(r.gpu[k] > 0, `GPU ${k} > 0`);
      assert.equal(r.gpu[k], r.cpu[k], `GPU and CPU ${k}`);
    }
    assert.equal(r.gpu.fingerprint, r.cpu.fingerprint, 'GPU and CPU fingerprints');
    assert.equal(r.match, 'true');
    assert.match(r.timesText, /traverse|timestamps unavailable/);
    const px = await contactPixels(page);
    console.log(`e2e default: canvas contact pixels red ${px.red}, orange ${px.orange}`);
    assert.ok(px.red > 0 && px.orange > 0, 'contacts drawn on the canvas');
    if (consoleErrors.length) console.log(`e2e default: console errors: ${consoleErrors.join(' | ')}`);
  } finally {
    await context.close();
  }
});

test('Run reruns with the controls: h = 0 finds no vertex-face or edge-edge contacts', { timeout: TEST_TIMEOUT_MS }, async () => {
  const { context, page, errors } = await open();
  try {
    await page.goto(`${base}/index.html?triangles=1000&thickness=0.5`, { timeout: 30_000 });
    assert.equal(await finalState(page), 'done');
    const first = await readResult(page);
    assert.ok(first.gpu.vertexFace > 0);
    await page.fill('#triangles', '1500');
    await page.$eval('#thickness', (el) => {
      el.value = '0';
      el.dispatchEvent(new Event('input'));
    });
    // The click handler sets "running" before its first await, so the wait below sees the rerun.
    await page.click('#run');
    assert.equal(await finalState(page), 'done');
    const r = await readResult(page);
    report('h=0', r);
    assert.deepEqual(errors, []);
    assert.match(r.scene, /^folded cloth: 1,5\d\d triangles/);
    assert.equal(r.gpu.vertexFace, 0);
    assert.equal(r.gpu.edgeEdge, 0);
    assert.ok(r.gpu.pairs > 0, 'adjacent pairs remain at h = 0');
    assert.equal(r.gpu.pairs, r.cpu.pairs);
    assert.equal(r.match, 'true');
  } finally {
    await context.close();
  }
});

test('a clear message where WebGPU is missing', { timeout: TEST_TIMEOUT_MS }, async () => {
  const { context, page, errors } = await open(() => {
    Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined, configurable: true });
  });
  try {
    await page.goto(`${base}/index.html`, { timeout: 30_000 });
    assert.equal(await finalState(page, 30_000), 'no-webgpu');
    const status = await page.textContent('#status');
    console.log(`e2e no-webgpu: ${status}`);
    assert.match(status, /WebGPU is not available/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});

test('a clear message where WebGPU gives no adapter', { timeout: TEST_TIMEOUT_MS }, async () => {
  const { context, page, errors } = await open(() => {
    if (navigator.gpu) navigator.gpu.requestAdapter = async () => null;
  });
  try {
    await page.goto(`${base}/index.html`, { timeout: 30_000 });
    assert.equal(await finalState(page, 30_000), 'no-adapter');
    const status = await page.textContent('#status');
    console.log(`e2e no-adapter: ${status}`);
    assert.match(status, /no adapter/);
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
