// SPDX-License-Identifier: GPL-3.0-or-later
// End-to-end test of `polyskel view` (issue 7): makes a demo output (PolyCube labelling of the
// bundled spot), serves it on 127.0.0.1, opens the page in headless Debian Chromium driven by
// playwright-core (the system browser, nothing downloaded), waits for the model to load, takes
// a screenshot and checks that it is not blank and that the page shows the report's numbers.
// Usage: node view_e2e.mjs POLYSKEL DATA_DIR WORK_DIR NODE_MODULES_DIR
// Exit 0 pass, 1 fail, 77 skipped (no Chromium or no playwright-core).
import { spawn, execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { inflateSync } from 'node:zlib';

const [polyskel, dataDir, work, nodeModules] = process.argv.slice(2);
const skip = (why) => { console.log(`SKIP: ${why}`); process.exit(77); };
const fail = (why) => { console.log(`FAIL: ${why}`); process.exitCode = 1; };

const browserPath = process.env.CHROMIUM || ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find(existsSync);
if (!browserPath) skip('no chromium (apt-get install chromium)');
let chromium;
try {
  ({ chromium } = createRequire(join(resolve(nodeModules), 'noop.js'))('playwright-core'));
} catch (e) {
  skip(`no playwright-core in ${nodeModules} (scripts/build_viewer.sh installs it)`);
}

// Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what Chromium writes) to {width, height, rgb}.
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('unsupported PNG');
      channels = { 2: 3, 6: 4 }[data[9]];
      if (!channels) throw new Error('unsupported PNG colour type ' + data[9]);
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') break;
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat)), stride = width * channels;
  const rgb = Buffer.alloc(width * height * 3);
  let prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? cur[i - channels] : 0, b = prev[i], c = i >= channels ? prev[i - channels] : 0;
      let p = 0;
      if (f === 1) p = a; else if (f === 2) p = b; else if (f === 3) p = (a + b) >> 1;
      else if (f === 4) { const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c); p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[i] = (row[i] + p) & 255;
    }
    for (let x = 0; x < width; x++) for (let k = 0; k < 3; k++) rgb[(y * width + x) * 3 + k] = cur[x * channels + k];
    [prev, cur] = [cur, prev];
  }
  return { width, height, rgb };
}

// 1. A demo output: the PolyCube labelling of spot (under a second).
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
execFileSync(polyskel, ['-q', 'polycube', join(dataDir, 'spot.obj'), '-o', join(work, 'polycube'), '--stage', 'labeling'],
             { stdio: ['ignore', 'ignore', 'inherit'] });
const report = JSON.parse(readFileSync(join(work, 'polycube', 'report.json'), 'utf8'));
// And a three-node skeleton (.skel: id, centre, radius, neighbours): drawn as spheres sized by
// the radii, with its numbers listed under its toggle.
writeFileSync(join(work, 'line.skel'),
              'ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n3\n0 0 0 0 0.2 1 1\n1 0 0.3 0 0.3 2 0 2\n2 0 0.6 0 0.25 1 1\n');

// 2. Serve it (the server stops by itself after 90 s whatever happens to this script).
const server = spawn(polyskel, ['view', work, '--max-seconds', '90'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  let out = '';
  const timer = setTimeout(() => reject(new Error('no address printed in 30 s: ' + out)), 30000);
  server.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
    if (m) { clearTimeout(timer); resolve(m[0]); }
  });
  server.on('exit', (code) => reject(new Error(`polyskel view exited (${code}): ${out}`)));
});
console.log(`server: ${url}`);

let browser;
const errors = [];
try {
  browser = await chromium.launch({
    executablePath: browserPath,
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
  });
  const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
  page.on('pageerror', (e) => errors.push(String(e)));
  // Chromium now and then (about 1 run in 6) reports the scene.glb fetch as net::ERR_ABORTED
  // although its whole body reached the page and the model loaded (status 'loaded', the view
  // is drawn): not a failure as long as the checks below pass. Every other failed request is.
  const aborted = [];
  page.on('requestfailed', (r) => {
    const why = (r.failure() && r.failure().errorText) || '';
    if (why === 'net::ERR_ABORTED' && r.url().endsWith('/scene.glb')) aborted.push(r.url());
    else errors.push('request failed: ' + r.url() + ' (' + why + ')');
  });
  page.on('console', (m) => { if (m.type() === 'error') errors.push('console: ' + m.text()); });
  await page.goto(url);
  await page.waitForSelector('#status[data-state="loaded"], #status[data-state="error"], #status[data-state="empty"]',
                             { timeout: 30000 });
  const state = await page.getAttribute('#status', 'data-state');
  if (aborted.length) console.log(`note: ${aborted.length} scene.glb fetch(es) reported aborted after loading`);
  if (state !== 'loaded') throw new Error(`page state ${state}: ${await page.textContent('#status')}; ${errors.join('; ')}`);
  // Let a few frames render.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await page.waitForTimeout(500);

  const shot = await page.screenshot({ path: join(work, 'viewer.png') });
  const box = await page.locator('#view').boundingBox();
  const { width, rgb } = decodePng(shot);
  let ink = 0, total = 0;
  for (let y = Math.ceil(box.y); y < Math.floor(box.y + box.height); y++)
    for (let x = Math.ceil(box.x); x < Math.floor(box.x + box.width); x++, total++) {
      const i = (y * width + x) * 3;
      if (rgb[i] < 235 || rgb[i + 1] < 235 || rgb[i + 2] < 235) ink++;
    }
  const share = ink / Math.max(total, 1);
  console.log(`screenshot ${join(work, 'viewer.png')}: ${(100 * share).toFixed(1)}% of the 3D view is not background`);
  if (share < 0.03) fail('the 3D view is (almost) blank');

  // The report's numbers are on the page.
  const text = await page.textContent('#reports');
  for (const [key, value] of [['final.charts', report.final.charts], ['final.corners', report.final.corners],
                              ['triangles', report.triangles]]) {
    const row = await page.locator('#reports tr', { hasText: key }).first().textContent().catch(() => '');
    if (!row.includes(String(value))) fail(`report number ${key} = ${value} not shown (row: '${row}')`);
  }
  if (!text.includes('polycube/report.json')) fail('report heading missing');
  const layers = await page.locator('#layers label').allTextContents();
  console.log(`layers: ${layers.join(' | ')}`);
  if (!layers.some((l) => l.includes('labels'))) fail('no labels layer toggle');
  if (!layers.some((l) => l.includes('skeleton'))) fail('no skeleton layer toggle');
  if ((await page.getAttribute('#status', 'data-skeletons')) !== '1') fail('skeleton nodes not drawn as spheres');
  const info = await page.textContent('#layers');
  if (!info.includes('nodes') || !info.includes('radius max')) fail(`skeleton numbers not listed: '${info}'`);
  // Toggling every layer off leaves a blank view.
  for (const input of await page.locator('#layers input').all()) await input.uncheck();
  await page.waitForTimeout(300);
  const blank = decodePng(await page.screenshot({ clip: box }));
  let left = 0;
  for (let i = 0; i < blank.rgb.length; i += 3) if (blank.rgb[i] < 235) left++;
  if (left > 0.005 * (blank.rgb.length / 3)) fail(`layer toggle did not hide the model (${left} pixels left)`);
  if (errors.length) fail('page errors: ' + errors.join('; '));
} catch (e) {
  fail(String(e && e.stack || e) + (errors.length ? '\n' + errors.join('\n') : ''));
} finally {
  if (browser) await browser.close();
  server.kill();
}
if (!process.exitCode) console.log('1 passed, 0 failed');
