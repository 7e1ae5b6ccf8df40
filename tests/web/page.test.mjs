// The page in a real browser: Debian's chromium, headless, driven by playwright-core, against
// `pemrender serve` on a free loopback port. A person's steps in order: upload a scene and a
// probe, see the render and its timings, change the preset, upload a corrupt probe, compare;
// then screenshots at 1920 and 360 px wide, checked for being more than a blank page.
//   node page.test.mjs PEMRENDER TOOLS_NODE_MODULES ASSETS_DIR OUT_DIR
// Exit 77 (skipped) where ../shared or chromium is absent. PEM_PAGE_SHOT=FILE.jpg (or .png)
// also saves the README's screenshot (1280 px wide, the helmet under venice).
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { after, before, test } from 'node:test';

const [binary, modules, assets, outDir] = process.argv.slice(2);
const chromiumPath = '/usr/bin/chromium';
const scene = path.join(assets, 'scenes/BoxTextured/glTF-Binary/BoxTextured.glb');
const probe = path.join(assets, 'probes/venice.hdr');
for (const [what, file] of [['../shared', scene], ['chromium', chromiumPath]]) {
  if (!fs.existsSync(file)) {
    console.error(`${what} is absent (${file}); skipped`);
    process.exit(77);
  }
}
const { chromium } = createRequire(path.resolve(modules, 'index.js'))('playwright-core');

const wait = { timeout: 90_000 };  // lavapipe builds PEM stacks on the CPU
const servers = [];
let serverLog = '';
let base;
let browser;
let page;
const pageErrors = [];

// `pemrender serve --listen 127.0.0.1:0 ARGS` prints the port it bound; its log goes to `log`.
function startServer(args = [], log = (chunk) => { serverLog += chunk; }) {
  const child = spawn(binary, ['serve', '--listen', '127.0.0.1:0', ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  servers.push(child);
  child.stderr.on('data', log);
  return new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const port = /127\.0\.0\.1:(\d+)/.exec(out);
      if (port) resolve(`http://127.0.0.1:${port[1]}`);
    });
    child.on('exit', (code) => reject(new Error(`pemrender serve exited with ${code}: ${serverLog}`)));
  });
}

async function stopServers() {
  for (const child of servers) {
    if (child.exitCode !== null) continue;
    child.removeAllListeners('exit');
    const exited = new Promise((resolve) => child.on('exit', resolve));
    child.kill('SIGTERM');
    await exited;
  }
}

before(async () => {
  base = await startServer();
  browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ['--no-sandbox'] });
  page = await browser.newPage({ viewport: { width: 1920, height: 1080 } });
  page.setDefaultTimeout(wait.timeout);
  page.on('pageerror', (error) => pageErrors.push(error.message));
  // Refused statuses are logged as "Failed to load resource"; the page shows those itself.
  page.on('console', (message) => {
    if (message.type() === 'error' && !message.text().startsWith('Failed to load resource'))
      pageErrors.push(message.text());
  });
  // Small and quick from the first render on.
  await page.goto(`${base}/?size=128&quality=draft`);
});

after(async () => {
  await browser?.close();
  await stopServers();
});

const text = (selector) => page.locator(selector).textContent();
const data = (selector, key) => page.locator(selector).evaluate((el, k) => el.dataset[k] ?? '', key);

// The render on show once it is of `scene`, `probe` and `quality` and its ETag is not `not`.
async function renderOf(scene, probe, quality, not = '') {
  await page.waitForFunction(([s, p, q, old]) => {
    const img = document.getElementById('render');
    return img.dataset.scene === s && img.dataset.probe === p && img.dataset.quality === q &&
      img.dataset.etag && img.dataset.etag !== old && img.complete && img.naturalWidth > 0;
  }, [scene, probe, quality, not], wait);
  return data('#render', 'etag');
}

// Decoded in a blank page (no CSP of ours there): how much the pixels vary.
async function pixelSpread(png) {
  const blank = await browser.newPage();
  try {
    return await blank.evaluate(async (uri) => {
      const img = new Image();
      img.src = uri;
      await img.decode();
      const canvas = new OffscreenCanvas(img.width, img.height);
      const g = canvas.getContext('2d');
      g.drawImage(img, 0, 0);
      const px = g.getImageData(0, 0, img.width, img.height).data;
      const colours = new Set();
      let sum = 0;
      let sum2 = 0;
      for (let i = 0; i < px.length; i += 4) {
        const y = 0.2126 * px[i] + 0.7152 * px[i + 1] + 0.0722 * px[i + 2];
        sum += y;
        sum2 += y * y;
        if (colours.size < 10000) colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      }
      const n = px.length / 4;
      return { width: img.width, height: img.height, colours: colours.size, sd: Math.sqrt(sum2 / n - (sum / n) ** 2) };
    }, `data:image/png;base64,${png.toString('base64')}`);
  } finally {
    await blank.close();
  }
}

let sceneId;
let probeId;
let uploadedEtag;

test('the page comes up with every control labelled, and renders the built-in scene at the settings in its address', async () => {
  await page.waitForFunction(() => document.getElementById('probe-info').dataset.id === 'default', null, wait);
  const unlabelled = await page.evaluate(() => [...document.querySelectorAll('input, select, button')]
    .filter((el) => !(el.labels?.length || el.getAttribute('aria-label') || el.textContent.trim()))
    .map((el) => el.id || el.outerHTML));
  assert.deepEqual(unlabelled, []);
  assert.equal(await page.locator('#quality').inputValue(), 'draft');
  await renderOf('default', 'default', 'draft');
});

test('an uploaded scene and probe render, with the stage timings and the PEM cache', async () => {
  await page.setInputFiles('#scene-file', scene);
  await page.waitForFunction(() => /^[0-9a-f]{32}$/.test(document.getElementById('scene-info').dataset.id ?? ''),
    null, wait);
  sceneId = await data('#scene-info', 'id');
  assert.match(await text('#scene-info'), /BoxTextured\.glb: 12 triangles/);
  await page.setInputFiles('#probe-file', probe);
  await page.waitForFunction(() => /^[0-9a-f]{32}$/.test(document.getElementById('probe-info').dataset.id ?? ''),
    null, wait);
  probeId = await data('#probe-info', 'id');
  assert.match(await text('#probe-figures'), /size1024 × 512/);
  assert.match(await text('#probe-figures'), /peak luminance\d/);
  await page.waitForFunction(() => {
    const img = document.getElementById('partition');
    return img.dataset.lights === '8' && img.complete && img.naturalWidth === 1024;
  }, null, wait);

  uploadedEtag = await renderOf(sceneId, probeId, 'draft');
  assert.equal(await page.locator('#render').evaluate((img) => img.naturalWidth), 128);
  const stages = await page.locator('#timings tbody th').allTextContents();
  for (const stage of ['queue', 'gbuffer', 'shading', 'encode']) assert.ok(stages.includes(stage), stages.join());
  const ms = await page.locator('#timings tbody td').allTextContents();
  assert.ok(ms.every((v) => Number.isFinite(Number(v))), ms.join());
  assert.match(await text('#render-facts'), /PEM stacks(from the cache|built for this render)/);
});

test('another preset gives a new image', async () => {
  await page.selectOption('#quality', 'balanced');
  const etag = await renderOf(sceneId, probeId, 'balanced', uploadedEtag);
  assert.notEqual(etag, uploadedEtag);
  assert.match(await text('#render-facts'), /balanced, 128 × 128/);
});

test('the arrow keys and a drag orbit the camera, each with a new image', async () => {
  let etag = await data('#render', 'etag');
  await page.focus('#view');
  await page.keyboard.press('ArrowLeft');
  assert.match(await text('#view-angles'), /^Azimuth -?\d+°, elevation -?\d+°, zoom 1\.00×\.$/);
  etag = await renderOf(sceneId, probeId, 'balanced', etag);
  const box = await page.locator('#view').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 20, { steps: 4 });
  await page.mouse.up();
  await renderOf(sceneId, probeId, 'balanced', etag);
});

test('a render over a limit names the setting, and the next good render clears it', async () => {
  await page.fill('#lights', '300');
  await page.locator('#lights').dispatchEvent('change');
  const line = page.locator('#problem p', { hasText: 'Rendering failed' });
  await line.waitFor(wait);
  assert.match(await line.textContent(), /over one of the service's limits — 300 lights .*256 \(the setting at fault: lights\)\.$/);
  await page.fill('#lights', '');
  await page.locator('#lights').dispatchEvent('change');
  // The same request as before the refusal, so the same image; the render's line and the
  // partition's go.
  await page.waitForFunction(() => document.getElementById('problem').textContent === '', null, wait);
  assert.match(await text('#render-state'), /^Rendered in \d+ ms/);
});

test('a corrupt probe shows the service\'s reason in words and keeps the probe before it', async () => {
  await page.setInputFiles('#probe-file', {
    name: 'broken.hdr', mimeType: 'image/vnd.radiance', buffer: Buffer.from('#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\nnot pixels'),
  });
  const line = page.locator('#problem p', { hasText: 'Uploading the probe' });
  await line.waitFor(wait);
  assert.match(await line.textContent(), /^Uploading the probe failed: the file could not be used — probe: .+\.$/);
  assert.equal(await data('#probe-info', 'id'), probeId);
});

test('a comparison with the reference shows relRMSE, FLIP and the heatmap', async () => {
  await page.selectOption('#compare-size', '64');
  await page.fill('#compare-samples', '16');
  await page.click('#compare-button');
  await page.waitForFunction(() => document.getElementById('compare-rel-rmse').textContent !== '', null, wait);
  assert.match(await text('#compare-rel-rmse'), /^\d+(\.\d+)? %$/);
  assert.match(await text('#compare-flip-mean'), /^\d/);
  await page.waitForFunction(() => document.getElementById('compare-heatmap').naturalWidth > 0, null, wait);
  await page.click('#compare-flip');
  assert.equal(await page.locator('#compare-split').inputValue(), '0');
});

test('the service panel names the device and the caches', async () => {
  await page.click('#status-refresh');
  await page.waitForFunction(() => document.querySelectorAll('#status-caches tbody tr').length === 5, null, wait);
  assert.match(await text('#status-figures'), /uploads1 probes, 1 scenes/);
});

test('screenshots at 1920 and 360 px wide are pictures, and 360 px needs no sideways scrolling', async () => {
  for (const width of [1920, 360]) {
    await page.setViewportSize({ width, height: width === 360 ? 800 : 1080 });
    const file = path.join(outDir, `page-${width}.png`);
    const png = await page.screenshot({ path: file, fullPage: true });
    const spread = await pixelSpread(png);
    assert.equal(spread.width, width);
    assert.ok(spread.colours > 200 && spread.sd > 10, `${file}: ${JSON.stringify(spread)}`);
  }
  assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= 360));
  assert.deepEqual(pageErrors, []);
  assert.doesNotMatch(serverLog, /vulkan_validation/);
});

test('under --token-file the page asks for the token, and works once it is typed in', async () => {
  const tokens = path.join(outDir, 'page-tokens');
  fs.writeFileSync(tokens, 'page-secret\n');
  const guarded = await startServer(['--token-file', tokens], () => {});
  const other = await browser.newPage();
  other.setDefaultTimeout(wait.timeout);
  try {
    await other.goto(`${guarded}/?size=64&quality=draft`);  // 64 is not a choice: 256 stays
    const line = other.locator('#problem p', { hasText: 'needs an access token' });
    await line.waitFor(wait);
    assert.equal(await other.locator('#problem p').count(), 1);
    assert.ok(await other.locator('#token-box').evaluate((d) => d.open));
    await other.fill('#token', 'page-secret');
    await other.locator('#token').dispatchEvent('change');
    await other.waitForFunction(() => document.getElementById('render').dataset.scene === 'default' &&
      document.getElementById('render').naturalWidth === 256, null, wait);
    await line.waitFor({ state: 'detached', ...wait });
  } finally {
    await other.close();
  }
});

test('the README\'s screenshot', { skip: !process.env.PEM_PAGE_SHOT }, async () => {
  const shot = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  shot.setDefaultTimeout(wait.timeout);
  await shot.goto(`${base}/?size=384&quality=balanced`);
  await shot.setInputFiles('#scene-file', path.join(assets, 'scenes/DamagedHelmet/glTF-Binary/DamagedHelmet.glb'));
  await shot.setInputFiles('#probe-file', probe);
  await shot.waitForFunction(() => {
    const img = document.getElementById('render');
    return img.dataset.probe?.length === 32 && img.dataset.scene?.length === 32 && img.naturalWidth === 384 &&
      document.getElementById('scene-info').textContent.startsWith('DamagedHelmet');
  }, null, wait);
  await shot.click('#compare-button');
  await shot.waitForFunction(() => document.getElementById('compare-state').textContent.startsWith('A:'), null, wait);
  await shot.locator('#compare-split').fill('50');
  // JPEG: a photograph of a page full of renders is a quarter of the PNG's size.
  const jpeg = /\.jpe?g$/i.test(process.env.PEM_PAGE_SHOT);
  await shot.screenshot({ path: process.env.PEM_PAGE_SHOT, fullPage: true, ...(jpeg ? { type: 'jpeg', quality: 70 } : {}) });
  await shot.close();
});
