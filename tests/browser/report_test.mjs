// SPDX-License-Identifier: MPL-2.0
// Headless-browser test of the HTML reports (registered in CTest as browser.report_demo):
//   node tests/browser/report_test.mjs --isosym build/isosym --out build/browser-test [--shared ../shared]
// Runs `isosym demo` (and detect --report on a TOSCA shape when ../shared/data has one), opens
// each report from disk in Debian's chromium through playwright-core and checks that the
// canvas is drawn and not blank, that switching the symmetry (and the mode) changes the
// colours, that the page made no request outside its folder and raised no error; saves
// screenshots under --out/screenshots. Exits 77 (CTest: skipped) without chromium or
// web/node_modules.
import { execFileSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const root = resolve(here, '..', '..');
const args = process.argv.slice(2);
const arg = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const isosym = resolve(arg('--isosym', join(root, 'build', 'isosym')));
const out = resolve(arg('--out', join(root, 'build', 'browser-test')));
const shared = resolve(arg('--shared', join(root, '..', 'shared')));
const chromiumPath = arg('--chromium', '/usr/bin/chromium');

function skip(why) {
  console.log(`SKIPPED: ${why}`);
  process.exit(77);
}
if (!existsSync(chromiumPath)) skip(`${chromiumPath} not found (bash scripts/install-deps.sh installs Debian's chromium)`);
let chromium;
try {
  const require = createRequire(join(root, 'web', 'package.json'));
  ({ chromium } = require('playwright-core'));
} catch {
  skip('web/node_modules has no playwright-core (run bash scripts/install-web.sh)');
}
if (!existsSync(isosym)) {
  console.error(`FAILED: ${isosym} not built`);
  process.exit(1);
}

let passed = 0;
let failed = 0;
function check(ok, what) {
  if (ok) {
    passed++;
    console.log(`  ok   ${what}`);
  } else {
    failed++;
    console.log(`  FAIL ${what}`);
  }
  return ok;
}

function run(cmd, cmdArgs) {
  const t = Date.now();
  const stdout = execFileSync(cmd, cmdArgs, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] });
  return { stdout, seconds: (Date.now() - t) / 1000 };
}

function folderBytes(dir) {
  let total = 0;
  for (const f of readdirSync(dir, { withFileTypes: true })) {
    const p = join(dir, f.name);
    total += f.isDirectory() ? folderBytes(p) : statSync(p).size;
  }
  return total;
}

mkdirSync(join(out, 'screenshots'), { recursive: true });

// 1. The demo, timed (the README promises under a minute after the build).
console.log('isosym demo');
const demoDir = join(out, 'demo');
const demo = run(isosym, ['demo', '--out', demoDir, '-q']);
console.log(`  demo took ${demo.seconds.toFixed(1)} s`);
check(demo.seconds < 120, `demo ran in ${demo.seconds.toFixed(1)} s (target 60 s on an idle machine)`);
check(/Open the report: file:\/\//.test(demo.stdout), 'demo prints the page to open');

const reports = [
  { name: 'pentapus', dir: join(demoDir, 'pentapus'), minSymmetries: 10, space: true },
  { name: 'humanoid-posed', dir: join(demoDir, 'humanoid-posed'), minSymmetries: 2, space: true },
];
// The demo's humanoid has paired regions: the Voronoi cells of its landmarks closed under the
// detected reflection (--pair-seeds), as listed in region_seeds.txt.
{
  const seeds = join(demoDir, 'humanoid-posed', 'region_seeds.txt');
  if (check(existsSync(seeds), 'the demo wrote region seeds for the humanoid'))
    reports[1].regions = readFileSync(seeds, 'utf8').split(/\s+/).filter(Boolean).length;
}

// 2. A TOSCA shape (5k vertices) through detect --report, when the data is there, guided by
// three of its ground-truth pairs (1-based, X.vts[k] -> X.sym.vts[k]).
const tosca = join(shared, 'data', 'tosca_r_bcicp', 'Dataset', 'TOSCA_Isometric', 'vtx_5k', 'cat0.off');
const guidePairs = 3;
let guideConstraints = 0;  // a pair (a, a) on the mid-line is one constraint, others two
if (existsSync(tosca)) {
  console.log('isosym detect cat0 --report --pairs');
  const dir = join(out, 'cat0');
  const corres = join(dirname(tosca), 'corres');
  const lines = (f) => readFileSync(join(corres, f), 'utf8').trim().split(/\s+/);
  const src = lines('cat0.vts'), dst = lines('cat0.sym.vts');
  const pairs = join(out, 'cat0-pairs.txt');
  const picked = [0, 1000, 2000].slice(0, guidePairs);
  guideConstraints = picked.reduce((sum, k) => sum + (src[k] === dst[k] ? 1 : 2), 0);
  writeFileSync(pairs, picked.map((k) => `${src[k]} ${dst[k]}`).join('\n') + '\n');
  const r = run(isosym, ['detect', tosca, '--out', dir, '--report', '-q', '--pairs', pairs, '--pairs-base', '1']);
  console.log(`  detect + report took ${r.seconds.toFixed(1)} s`);
  reports.push({ name: 'tosca-cat0', dir, minSymmetries: 2, space: false });
} else {
  console.log(`(no TOSCA shape at ${tosca}: skipping that report)`);
}

// 3. Parts: the demo's own partial.json once `isosym partial` is in the demo, else a hand-made
// one (membership u = 1 on one side, the partial map = the first reflection there, -1 outside).
{
  const dir = join(demoDir, 'pentapus');
  let partsDir = dir;
  if (!existsSync(join(dir, 'partial.json'))) {
    partsDir = join(out, 'pentapus-parts');
    rmSync(partsDir, { recursive: true, force: true });
    cpSync(dir, partsDir, { recursive: true });
    const off = readFileSync(join(partsDir, 'pentapus.off'), 'utf8').split(/\s+/).filter(Boolean);
    const n = Number(off[1]);
    const map = readFileSync(join(partsDir, 'maps', 'map_1.txt'), 'utf8').split(/\s+/).filter(Boolean).map(Number);
    const points = [];
    [0, 0.4].forEach((cut, k) => {
      const u = [], pm = [];
      for (let v = 0; v < n; ++v) {
        const x = Number(off[4 + 3 * v]);
        u.push(x > cut ? 1 : Math.max(0, 1 - 4 * (cut - x)));
        pm.push(u[v] > 0.5 ? map[v] : -1);
      }
      writeFileSync(join(partsDir, `membership_${k}.txt`), u.join('\n') + '\n');
      writeFileSync(join(partsDir, `partial_map_${k}.txt`), pm.join('\n') + '\n');
      points.push({ index: k, lambda: 0.3 + 0.3 * k, eta: 0.1, membership: `membership_${k}.txt`,
        map: `partial_map_${k}.txt`, area_fraction: u.reduce((a, b) => a + b, 0) / n, boundary_length: 1 + k,
        distortion_max: 0.02 / (k + 1), distortion_mean: 0.004 / (k + 1), pareto: true });
    });
    writeFileSync(join(partsDir, 'partial.json'), JSON.stringify({ parameters: { hand_made: true }, points, timings_s: { total: 0 } }));
    run(isosym, ['report', partsDir]);
  }
  reports.push({ name: 'pentapus-parts', dir: partsDir, minSymmetries: 10, space: true, parts: true });
}

// 4. Each report in the browser.
const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'],
});
try {
  for (const rep of reports) {
    console.log(`report ${rep.name}`);
    const index = join(rep.dir, 'index.html');
    if (!check(existsSync(index), `${index} exists`)) continue;
    const bytes = folderBytes(rep.dir);
    const reportBytes = folderBytes(join(rep.dir, 'report_files')) + statSync(index).size;
    console.log(`  result folder ${(bytes / 1e6).toFixed(2)} MB, report page + data ${(reportBytes / 1e6).toFixed(2)} MB`);
    check(reportBytes < 5e6, `report under 5 MB (${(reportBytes / 1e6).toFixed(2)} MB)`);

    const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
    // Software WebGL on 2 busy cores can take well over playwright's 30 s default.
    page.setDefaultTimeout(120000);
    const folderUrl = pathToFileURL(rep.dir).href + '/';
    const outside = [];
    const errors = [];
    page.on('request', (req) => {
      if (!req.url().startsWith(folderUrl)) outside.push(req.url());
    });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push(m.text());
    });
    const t0 = Date.now();
    await page.goto(pathToFileURL(index).href);
    await page.waitForFunction(() => document.body.dataset.state === 'ready', null, { timeout: 120000 });
    const openSeconds = (Date.now() - t0) / 1000;
    console.log(`  opened and drawn in ${openSeconds.toFixed(2)} s`);
    check(openSeconds < 10, `page ready in ${openSeconds.toFixed(2)} s (target 2 s)`);

    const state = await page.evaluate(() => window.isosymViewer.state());
    check(state.webgl, 'WebGL viewer created');
    const first = await page.evaluate(() => window.isosymViewer.pixels());
    check(first && first.fraction > 0.03,
      `canvas is drawn and not blank (${first ? (100 * first.fraction).toFixed(1) : 0}% of its pixels differ from the background)`);
    const options = await page.$$eval('#symmetry-select option', (os) => os.map((o) => o.value));
    check(options.length >= rep.minSymmetries, `${options.length} symmetries in the selector (expected >= ${rep.minSymmetries})`);
    await page.screenshot({ path: join(out, 'screenshots', `${rep.name}.png`) });
    // A reflection shows its fixed curve; other maps none.
    const shown = await page.evaluate(() => ({
      kind: (window.ISOSYM_DATA.meta.symmetries[window.isosymViewer.state().symmetry] || {}).kind,
      segments: Number(document.body.dataset.curveSegments),
    }));
    if (shown.kind === 'reflection') {
      check(shown.segments > 20, `the reflection's fixed curve is drawn (${shown.segments} segments)`);
      const note = await page.$eval('#colorbar', (e) => e.textContent);
      check(/halves of 0\.\d+ and 0\.\d+ of the area/.test(note), `the halves' areas are shown: "${note.slice(note.indexOf('The fixed'))}"`);
    }
    else check(shown.segments === 0, `a ${shown.kind} draws no fixed curve`);
    // The pentapus's first turn shows its two poles.
    if (rep.name === 'pentapus') {
      const turn = await page.evaluate(() => window.ISOSYM_DATA.meta.symmetries.findIndex((s) => s.kind === 'rotation'));
      if (check(turn > 0, `the pentapus has a rotation (${turn})`)) {
        await page.evaluate((k) => window.isosymViewer.selectSymmetry(k), turn);
        await page.waitForFunction((k) => document.body.dataset.state === 'ready' && document.body.dataset.symmetry === String(k), turn);
        const poles = await page.evaluate(() => Number(document.body.dataset.fixedPoints));
        check(poles === 2, `the turn's fixed points are drawn (${poles})`);
        await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-turn-poles.png`) });
        await page.evaluate((k) => window.isosymViewer.selectSymmetry(k), state.symmetry);
        await page.waitForFunction((k) => document.body.dataset.state === 'ready' && document.body.dataset.symmetry === String(k), state.symmetry);
      }
    }

    // The guided TOSCA report: the guide's landmarks, where the pairs and the symmetry put them.
    if (rep.name === 'tosca-cat0' && shown.kind === 'reflection') {
      const marks = await page.evaluate(() => Number(document.body.dataset.guidePoints));
      check(marks === guideConstraints, `the guide's ${guideConstraints} landmarks are drawn (${marks})`);
      const note = await page.$eval('#colorbar', (e) => e.textContent);
      const m = /Guide: \d+ landmarks, the farthest ([0-9.]+) of the diameter/.exec(note);
      check(m && Number(m[1]) <= 0.05, `the guide's error is shown: "${m ? m[0] : note}"`);
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-guide.png`) });
      // Nested parameters (the guide's, ZoomOut's) are listed by dotted key, not as "[object Object]".
      const cells = await page.$$eval('table.kv td', (tds) => tds.map((t) => t.textContent));
      check(!cells.includes('[object Object]') && cells.includes('guide.pairs') && cells.includes('zoomout.k_final'),
        'the parameter table lists guide.pairs and zoomout.k_final');
    }

    // Another symmetry: other colours.
    const other = options.find((v) => v !== String(state.symmetry));
    if (other !== undefined) {
      await page.selectOption('#symmetry-select', other);
      await page.waitForFunction((k) => document.body.dataset.state === 'ready' && document.body.dataset.symmetry === k, other);
      const second = await page.evaluate(() => window.isosymViewer.pixels());
      check(second.hash !== first.hash, `switching symmetry ${state.symmetry} -> ${other} changes the colours`);
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-symmetry${other}.png`) });
      // Local asymmetry heat map (of the first selected symmetry, not the identity's zeros).
      await page.selectOption('#symmetry-select', String(state.symmetry));
      await page.selectOption('#mode-select', 'asymmetry');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'asymmetry');
      const third = await page.evaluate(() => window.isosymViewer.pixels());
      check(third.hash !== second.hash, 'the asymmetry heat map differs from the correspondence colours');
      check(await page.$('#colorbar .ramp') !== null, 'the heat map has a colour bar');
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-asymmetry.png`) });
      // The signed area asymmetry: a mode of its own, drawn with a colour bar running through 0.
      await page.selectOption('#mode-select', 'area');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'area');
      const fourth = await page.evaluate(() => window.isosymViewer.pixels());
      check(fourth.fraction > 0.03 && fourth.hash !== third.hash, 'the signed area asymmetry is drawn, unlike the local asymmetry');
      const ticks = await page.$$eval('#colorbar .ticks span', (t) => t.map((e) => Number(e.textContent)));
      check(ticks.length === 3 && ticks[0] === -ticks[2] && ticks[1] === 0, `the area colour bar is centred on 0 (${ticks})`);
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-area.png`) });
      // The rigid fit's mirror distance: unsigned, its colour bar from 0.
      await page.selectOption('#mode-select', 'mirror');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'mirror');
      const fifth = await page.evaluate(() => window.isosymViewer.pixels());
      check(fifth.fraction > 0.03 && fifth.hash !== fourth.hash, 'the mirror distance is drawn, unlike the area asymmetry');
      const mirrorTicks = await page.$$eval('#colorbar .ticks span', (t) => t.map((e) => Number(e.textContent)));
      check(mirrorTicks.length === 3 && mirrorTicks[0] === 0 && mirrorTicks[2] >= 0.01,
        `the mirror colour bar runs from 0 to at least 0.01 of the diameter (${mirrorTicks})`);
      const mirrorCaption = await page.$eval('#viewer .caption', (e) => e.textContent);
      check(mirrorCaption.includes('rigid'), `the caption names the rigid fit (${mirrorCaption})`);
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-mirror.png`) });
      // The signed distance to the surface: its colour bar centred on 0.
      await page.selectOption('#mode-select', 'surface');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'surface');
      const sixth = await page.evaluate(() => window.isosymViewer.pixels());
      check(sixth.fraction > 0.03 && sixth.hash !== fifth.hash, 'the surface distance is drawn, unlike the mirror distance');
      const surfaceTicks = await page.$$eval('#colorbar .ticks span', (t) => t.map((e) => Number(e.textContent)));
      check(surfaceTicks.length === 3 && surfaceTicks[0] === -surfaceTicks[2] && surfaceTicks[1] === 0 && surfaceTicks[2] >= 0.01,
        `the surface colour bar is centred on 0, at least ±0.01 (${surfaceTicks})`);
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-surface.png`) });
    }
    check(await page.$('#cayley-table') !== null, 'Cayley table shown');
    const groupName = await page.$eval('#group-name', (e) => e.textContent).catch(() => '');
    console.log(`  group shown: ${groupName}`);
    if (rep.name === 'pentapus') check(groupName === 'D5', `pentapus group is D5 (${groupName})`);
    if (rep.space) {
      const dots = await page.$$eval('#space-plot circle', (c) => c.length);
      check(dots > 20, `symmetry-space scatter has ${dots} points`);
      await page.$eval('#space-plot', (e) => e.scrollIntoView());
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-space.png`), fullPage: true });
    }
    if (rep.regions) {
      await page.selectOption('#symmetry-select', '1');
      await page.selectOption('#mode-select', 'regions');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'regions' &&
        document.body.dataset.symmetry === '1');
      const regions = await page.evaluate(() => window.isosymViewer.pixels());
      check(regions.fraction > 0.03, 'paired regions drawn');
      const rows = await page.$$eval('#region-table tr', (r) => r.length - 1);
      check(rows === rep.regions, `paired-region table lists ${rows} regions (expected ${rep.regions})`);
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-regions.png`) });
      await page.click('#region-table tr:nth-child(2)');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.region === '0');
      const pair = await page.evaluate(() => window.isosymViewer.pixels());
      check(pair.hash !== regions.hash, 'clicking a region shows its pair alone');
      const selected = await page.$$eval('#region-table tr.selected', (r) => r.length);
      check(selected === 1, 'the clicked region row is marked');
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-region-pair.png`) });
    }
    if (rep.parts) {
      const partOptions = await page.$$eval('#part-select option', (os) => os.map((o) => o.value));
      check(partOptions.length >= 1, `${partOptions.length} parts in the part selector`);
      const before = await page.evaluate(() => window.isosymViewer.pixels());
      await page.selectOption('#mode-select', 'membership');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'membership');
      const member = await page.evaluate(() => window.isosymViewer.pixels());
      check(member.hash !== before.hash && member.fraction > 0.03, 'part membership heat map drawn');
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-membership.png`) });
      if (partOptions.length > 1) {
        await page.selectOption('#part-select', partOptions[1]);
        await page.waitForFunction(() => document.body.dataset.state === 'ready');
        const other = await page.evaluate(() => window.isosymViewer.pixels());
        check(other.hash !== member.hash, 'selecting another part changes the heat map');
      }
      await page.selectOption('#mode-select', 'partmap');
      await page.waitForFunction(() => document.body.dataset.state === 'ready' && document.body.dataset.mode === 'partmap');
      await page.screenshot({ path: join(out, 'screenshots', `${rep.name}-partial-map.png`) });
    }
    check(outside.length === 0, `no request outside the report folder${outside.length ? ': ' + outside.slice(0, 3).join(', ') : ''}`);
    check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.slice(0, 3).join(' | ') : ''}`);
    await page.close();
  }
} finally {
  await browser.close();
}

// 5. PNG pictures through headless chromium (isosym report --png) on the smallest report.
{
  const rep = reports.find((r) => r.name === 'tosca-cat0') || reports.find((r) => r.name === 'humanoid-posed');
  console.log(`isosym report ${rep.name} --png`);
  const r = run(isosym, ['report', rep.dir, '--png']);
  const pngs = JSON.parse(r.stdout).png || [];
  console.log(`  ${pngs.length} pictures in ${r.seconds.toFixed(1)} s`);
  check(pngs.length >= 2 && pngs.every((f) => existsSync(join(rep.dir, f)) && statSync(join(rep.dir, f)).size > 10000),
    `--png wrote ${pngs.join(', ')}`);
  for (const view of ['area_1.png', 'mirror_1.png', 'surface_1.png'])
    check(pngs.some((f) => f.endsWith(view)), `--png draws ${view}`);
}

console.log(`screenshots in ${join(out, 'screenshots')}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
