// Browser test of the viewer (issue 14): the real `hquad serve` on the sample
// mesh, the built page in Debian's headless chromium (puppeteer-core from
// web/node_modules; no browser is downloaded). Places a minimum and a maximum
// by clicking the canvas, remeshes, checks the statistics and the downloaded
// OBJ with `hquad info`, and saves screenshots to build/test-artifacts/.
//
// Run: node --test tests/web/   (scripts/test.sh does, after the build).
// HQUAD_BUILD_DIR (default build/) is where hquad and web/ are; CHROMIUM the browser.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const buildDir = path.resolve(process.env.HQUAD_BUILD_DIR ?? path.join(root, 'build'));
const hquad = path.join(buildDir, 'hquad');
const sample = path.join(root, 'data', 'sample.obj');
const artifacts = path.join(buildDir, 'test-artifacts');
const downloads = path.join(artifacts, 'downloads');
const chromium = process.env.CHROMIUM ?? '/usr/bin/chromium';
const puppeteer = createRequire(path.join(root, 'web', 'package.json'))('puppeteer-core');

const TARGET = 3000; // vertices asked of the remesh (the sample gives this within 10%)

let server;
let url;
let browser;
let page;

/** Starts `hquad serve` on a free port; resolves with the URL it prints first. */
function startServer() {
  return new Promise((resolve, reject) => {
    server = spawn(hquad, ['serve', sample, '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    const timer = setTimeout(() => reject(new Error(`hquad serve printed no URL in 20 s: ${err}`)), 20000);
    server.stdout.on('data', (d) => {
      out += d;
      const line = out.split('\n')[0];
      if (out.includes('\n')) {
        clearTimeout(timer);
        if (/^http:\/\/127\.0\.0\.1:\d+\/$/.test(line)) resolve(line);
        else reject(new Error(`hquad serve's first line is not its URL: ${line}`));
      }
    });
    server.stderr.on('data', (d) => (err += d));
    server.on('exit', (code) => reject(new Error(`hquad serve exited (${code}): ${err}`)));
  });
}

function inputInfo(file, strict = false) {
  return JSON.parse(execFileSync(hquad, ['info', file, '--json', ...(strict ? ['--strict'] : [])], { encoding: 'utf8' }));
}

async function waitForFile(file, timeoutMs) {
  const end = Date.now() + timeoutMs;
  let size = -1;
  while (Date.now() < end) {
    // Chromium writes to a .crdownload file and renames it when done.
    if (fs.existsSync(file)) {
      const now = fs.statSync(file).size;
      if (now > 0 && now === size) return;
      size = now;
    }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`${file} was not downloaded in ${timeoutMs} ms`);
}

/** Text of element `id`. */
const text = (id) => page.$eval(`#${id}`, (e) => e.textContent.trim());

/** Waits until the page has no field solve running; returns its state ('ready' | 'error'). */
async function fieldSettled() {
  await page.waitForFunction(() => ['ready', 'error'].includes(document.body.dataset.fieldState), { timeout: 15000 });
  return page.evaluate(() => document.body.dataset.fieldState);
}

before(async () => {
  fs.mkdirSync(artifacts, { recursive: true });
  fs.rmSync(downloads, { recursive: true, force: true });
  fs.mkdirSync(downloads, { recursive: true });
  url = await startServer();
  browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    // Root in a container has no user namespaces for the sandbox; WebGL runs
    // on SwiftShader (software), as there is no GPU.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1280,800'],
    defaultViewport: { width: 1280, height: 800 },
  });
  page = await browser.newPage();
  page.on('pageerror', (e) => console.error('page error:', e.message));
  page.on('console', (m) => m.type() === 'error' && console.error('page console:', m.text()));
  const cdp = await page.createCDPSession();
  await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads });
});

after(async () => {
  // What the page showed last, for a failure's post-mortem.
  await page?.screenshot({ path: path.join(artifacts, 'viewer_last.png') }).catch(() => {});
  await browser?.close();
  if (server && server.exitCode === null) {
    const exited = new Promise((r) => server.once('exit', (code, signal) => r({ code, signal })));
    server.kill('SIGINT');
    // A server that does not stop is a failure, not a hung test run.
    const timer = setTimeout(() => server.kill('SIGKILL'), 10000);
    const { code, signal } = await exited;
    clearTimeout(timer);
    assert.equal(signal, null, 'hquad serve stops on SIGINT within 10 s');
    assert.equal(code, 0, 'hquad serve exits 0 on SIGINT');
  }
});

test('the viewer places a minimum and a maximum, remeshes, and its OBJ is a closed manifold of the input topology', async () => {
  await page.goto(url, { waitUntil: 'load' });
  assert.equal(await fieldSettled(), 'ready', `automatic field shown: ${await text('status')}`);
  await page.waitForFunction(() => Number(document.body.dataset.frames ?? 0) > 0);

  // Two visible surface points far apart: the first visible vertex, and the
  // visible one farthest from it.
  const [a, b] = await page.evaluate(() => {
    const v = window.hquadViewer;
    const n = v.state.input.vertexCount;
    const seen = [];
    for (let i = 0; i < n; i += 7) {
      const c = v.clientPointOfVertex(i);
      if (c.visible) seen.push({ i, ...c, p: v.state.input.position(i) });
    }
    const first = seen[0];
    let far = first;
    for (const s of seen) {
      if (Math.hypot(...s.p.map((x, k) => x - first.p[k])) > Math.hypot(...far.p.map((x, k) => x - first.p[k]))) far = s;
    }
    return [first, far];
  });
  assert.ok(a && b && a.i !== b.i, 'two visible vertices to click');

  await page.click('input[name="click-value"][value="min"]');
  await page.mouse.click(a.x, a.y);
  await fieldSettled();
  await page.click('input[name="click-value"][value="max"]');
  await page.mouse.click(b.x, b.y);
  await page.waitForFunction(() => document.querySelectorAll('#constraint-list li').length === 2);
  assert.equal(await fieldSettled(), 'ready', `field for a minimum and a maximum: ${await text('status')}`);

  assert.equal(await text('crit-minima'), '1');
  assert.equal(await text('crit-maxima'), '1');
  // The sample is a torus (chi 0): one minimum and one maximum need two saddles.
  assert.equal(await text('crit-saddles'), '2');
  assert.equal(await text('crit-morse'), 'ok');
  await page.screenshot({ path: path.join(artifacts, 'viewer_field.png') });

  // The constraint file the page saves names the clicked vertices by input index.
  await page.click('#save-constraints');
  const constraintsFile = path.join(downloads, 'sample_constraints.json');
  await waitForFile(constraintsFile, 5000);
  const saved = JSON.parse(fs.readFileSync(constraintsFile, 'utf8'));
  const inputVertex = await page.evaluate(() => {
    const s = window.hquadViewer.state;
    return s.items.map((it) => s.input.inputVertex[it.anchors[0].vertex]);
  });
  assert.deepEqual(saved, { points: [{ vertex: inputVertex[0], value: 'min' }, { vertex: inputVertex[1], value: 'max' }] });

  // A first remesh for another target, superseded at once by the second.
  await page.$eval('#opt-target', (e) => (e.value = '1500'));
  await page.click('#remesh');
  await page.waitForFunction(() => !!window.hquadViewer.runner.current);
  const first = await page.evaluate(() => window.hquadViewer.runner.current);
  await page.$eval('#opt-target', (e, t) => (e.value = String(t)), TARGET);
  await page.click('#remesh');
  await page.waitForFunction((j) => (window.hquadViewer.runner.current ?? j) !== j, {}, first);
  await page.waitForFunction(() => !!document.body.dataset.result, { timeout: 45000 });
  const second = await page.evaluate(() => window.hquadViewer.runner.current);
  assert.equal(await page.evaluate(() => document.body.dataset.result), second, 'the result shown is the second remesh');
  assert.match(await text('progress-text'), /^done in /);
  const vertices = Number(await page.$eval('#stats', (e) => e.dataset.vertices));
  assert.ok(Math.abs(vertices - TARGET) <= 0.1 * TARGET, `${vertices} vertices for a target of ${TARGET}`);
  assert.equal(await text('stat-target'), '3,000');
  assert.match(await text('stat-vertices'), /^[\d,]+ \([+−]\d+\.\d%\)$/);
  await page.screenshot({ path: path.join(artifacts, 'viewer_result.png') });
  await page.click('#show-beside');
  await page.screenshot({ path: path.join(artifacts, 'viewer_beside.png') });
  await page.click('#show-lines');
  await page.screenshot({ path: path.join(artifacts, 'viewer_beside_lines.png') });

  // The downloaded OBJ passes the project's own checks: closed, manifold,
  // oriented (--strict refuses anything else), the input's Euler characteristic.
  await page.click('#download-obj');
  const obj = path.join(downloads, 'remeshed.obj');
  await waitForFile(obj, 10000);
  const input = inputInfo(sample);
  const out = inputInfo(obj, true);
  assert.equal(out.vertices, vertices);
  assert.equal(out.boundary_loops, 0);
  assert.equal(out.components, input.components);
  assert.equal(out.euler_characteristic, input.euler_characteristic);
  for (const [repair, count] of Object.entries(out.repairs)) {
    if (repair !== 'triangulated_polygons') assert.equal(count, 0, `repairs.${repair}`);
  }

  // The command line with the saved constraint file makes the same bytes.
  const again = path.join(downloads, 'cli.obj');
  execFileSync(hquad, ['remesh', sample, again, '-c', constraintsFile, '--target-vertices', String(TARGET), '-q']);
  assert.ok(fs.readFileSync(again).equals(fs.readFileSync(obj)), 'hquad remesh -c <saved file> reproduces the download');
});
