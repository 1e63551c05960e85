// Browser test of OUTDIR/report.html (docs/report.md), in Debian's headless Chromium with
// WebGL through SwiftShader (no GPU needed):
//   node viewer/test/report.test.mjs OUTDIR [--screenshot FILE]
// Checks that the page loads without console errors, draws the model, shows as many blocks
// as OUTDIR/decomposition.json lists, that the exploded-view slider changes the picture and
// that clicking a block shows its figures, and, when a smoothed or blunted copy was decomposed,
// the deviation from the input (and with --simplify, what each trial gave). Exit 0: all passed; 1: a check failed; 77: skipped
// because there is no Chromium ($HFB_CHROMIUM or /usr/bin/chromium).
import {existsSync, readFileSync} from 'node:fs';
import {resolve} from 'node:path';
import {pathToFileURL} from 'node:url';

const SKIP = 77;
const args = process.argv.slice(2);
const outdir = args[0];
const screenshotIndex = args.indexOf('--screenshot');
const screenshot = screenshotIndex > 0 ? args[screenshotIndex + 1] : null;
if (!outdir) {
  console.error('usage: node viewer/test/report.test.mjs OUTDIR [--screenshot FILE]');
  process.exit(2);
}
const chromiumPath = process.env.HFB_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(chromiumPath)) {
  console.log(`skipped: no Chromium at ${chromiumPath} (scripts/setup installs it)`);
  process.exit(SKIP);
}
const {chromium} = await import('playwright-core');

const manifest = JSON.parse(readFileSync(resolve(outdir, 'decomposition.json'), 'utf8'));
const results = [];
function check(name, ok, detail = '') {
  results.push(ok);
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${detail ? ': ' + detail : ''}`);
}

// Pixel statistics of the 3D view, computed in the page: how many pixels differ from the
// background, one such pixel near their centre, and (with `previous`) how many pixels differ
// from an earlier snapshot.
function snapshot(previous) {
  const canvas = document.querySelector('#view canvas');
  const copy = document.createElement('canvas');
  copy.width = canvas.width;
  copy.height = canvas.height;
  const context = copy.getContext('2d');
  context.drawImage(canvas, 0, 0);
  const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
  const background = [243, 244, 246];
  let drawn = 0, sumX = 0, sumY = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    if (background.some((c, k) => Math.abs(pixels[i + k] - c) > 8)) {
      drawn += 1;
      sumX += (i / 4) % copy.width;
      sumY += Math.floor(i / 4 / copy.width);
    }
  }
  let best = null, bestDistance = Infinity;
  const cx = sumX / Math.max(drawn, 1), cy = sumY / Math.max(drawn, 1);
  for (let i = 0; i < pixels.length; i += 4 * 7) {
    const x = (i / 4) % copy.width, y = Math.floor(i / 4 / copy.width);
    const d = (x - cx) ** 2 + (y - cy) ** 2;
    if (d < bestDistance && background.some((c, k) => Math.abs(pixels[i + k] - c) > 40)) {
      best = {x, y};
      bestDistance = d;
    }
  }
  let changed = 0;
  if (previous) {
    const before = window.hfbTestSnapshots[previous];
    for (let i = 0; i < pixels.length; i += 4) {
      if ([0, 1, 2].some((k) => Math.abs(pixels[i + k] - before[i + k]) > 8)) changed += 1;
    }
  }
  window.hfbTestSnapshots = window.hfbTestSnapshots || {};
  const id = `s${Object.keys(window.hfbTestSnapshots).length}`;
  window.hfbTestSnapshots[id] = pixels;
  const scale = canvas.clientWidth / canvas.width;
  return {id, total: pixels.length / 4, drawn, changed,
    centre: best && {x: best.x * scale, y: best.y * scale}};
}

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
try {
  const page = await browser.newPage({viewport: {width: 1280, height: 800}});
  const errors = [];
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') {
      errors.push(`console ${message.type()}: ${message.text()}`);
    }
  });
  page.on('pageerror', (error) => errors.push(`page error: ${error.message}`));
  const started = Date.now();
  await page.goto(pathToFileURL(resolve(outdir, 'report.html')).href);
  const framesAfter = (n) => page.waitForFunction(
      (count) => Number(document.body.dataset.frames || 0) > count, n, {timeout: 60000});
  await page.waitForFunction(() => document.body.dataset.ready === 'true', null, {timeout: 60000});
  await framesAfter(0);
  check('page loads and draws', true, `${Date.now() - started} ms`);

  const blockCount = Number(await page.textContent('#block-count'));
  check('block count shown equals decomposition.json', blockCount === manifest.blocks.length,
      `${blockCount} shown, ${manifest.blocks.length} in decomposition.json`);
  const rows = await page.locator('#blocks tbody tr').count();
  check('block table has one row per block', rows === manifest.blocks.length, `${rows} rows`);

  const assembled = await page.evaluate(snapshot);
  check('the model is drawn (WebGL works)', assembled.drawn > 0.01 * assembled.total,
      `${(100 * assembled.drawn / assembled.total).toFixed(1)} % of the view`);

  const frames = Number(await page.evaluate(() => document.body.dataset.frames));
  await page.locator('#explode').fill('100');
  await framesAfter(frames);
  const exploded = await page.evaluate(snapshot, assembled.id);
  check('the exploded-view slider changes the picture', exploded.changed > 0.005 * exploded.total,
      `${(100 * exploded.changed / exploded.total).toFixed(1)} % of the pixels changed`);

  const view = await page.locator('#view canvas').boundingBox();
  if (exploded.centre) {
    await page.mouse.click(view.x + exploded.centre.x, view.y + exploded.centre.y);
  }
  const selected = await page.evaluate(() => document.body.dataset.selected);
  const panel = await page.textContent('#selection');
  check('clicking a block shows its figures',
      selected !== undefined && selected !== '' && panel.includes(`Block ${selected}`) &&
          panel.includes('stock') && panel.includes('volume'),
      `block ${selected}`);

  if (manifest.faithfulness) {
    const summary = await page.textContent('#summary');
    const blunting = manifest.faithfulness.blunting;
    const blunted = blunting && blunting.rounds > 0;
    const smoothedFirst = blunting && blunting.smooth_iterations > 0;
    const split = blunting && blunting.refined_faces > 0;
    const remeshed = blunting && blunting.remeshed_faces > 0;
    check('the deviation from the input is shown',
        summary.includes('deviation from the input') &&
            summary.includes(manifest.faithfulness.smoothed_mesh) &&
            (!blunted || summary.includes('sharp folds blunted')) &&
            (!smoothedFirst || summary.includes('surface smoothed for the folds')) &&
            (!split || summary.includes('triangles split for the folds')) &&
            (!remeshed || summary.includes('surface remeshed for the folds')),
        manifest.faithfulness.smoothed_mesh);
  }

  if (manifest.simplify_trials) {
    const summary = await page.textContent('#summary');
    const kept = manifest.simplify_trials.find((t) => t.chosen);
    check('the simplify trials are shown',
        summary.includes('simplified (--simplify)') &&
            summary.includes(`kept: ${kept.iterations === 0 ? 'as it is' : 'scale ' + kept.scale}`),
        `${manifest.simplify_trials.length} trials`);
  }

  if (screenshot) await page.screenshot({path: screenshot});
  check('no console errors or warnings', errors.length === 0, errors.join('; '));
} catch (error) {
  check('the page works', false, String(error));
} finally {
  await browser.close();
}
const failed = results.filter((ok) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
