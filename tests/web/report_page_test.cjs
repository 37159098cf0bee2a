// report.html in Chromium with no network: the paper mission (centralized
// reference) and a generated 24-UAV mission (the in-process swarm, 60 s)
// are flown, and each page must load with no error and no request, show its
// UAVs on the map and every chart. Screenshots: BUILD/tests/web-out/.
// Usage: node report_page_test.cjs BUILD_DIR
'use strict';
const { execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { launch, watchedPage, check, root } = require('./browser.cjs');

const build = path.resolve(process.argv[2] || path.join(root, 'build'));
const bin = (name) => path.join(build, 'tools', name);
const shots = path.join(build, 'tests', 'web-out');
const CHARTS = ['altitude', 'separation', 'backbone', 'lambda2', 'radar', 'missile', 'solver'];

// The map as drawn (FormationMap.Map.last: where each UAV, label, tick
// and marker went), read back against the canvas's own pixels.
async function checkMap(page, name) {
  const state = () => page.evaluate(() => {
    const { map, charts } = window.FORMATION_PAGE;
    const g = map.canvas.getContext('2d');
    const pixel = (x, y) => Array.from(g.getImageData(Math.round(x), Math.round(y), 1, 1).data.slice(0, 3));
    return { span: map.span(), last: map.last, width: map.canvas.width, height: map.canvas.height,
             pixels: map.last.uavs.map((u) => pixel(u.x, u.y)),
             altitudeColours: charts[0].series.slice(1).map((s) => s._stroke || s.stroke) };
  });
  const hex = (rgb) => '#' + rgb.map((v) => v.toString(16).padStart(2, '0')).join('');
  const at = async (step) => {
    await page.locator('#step').fill(String(step));
    await page.locator('#step').dispatchEvent('input');
    return state();
  };
  const K0 = await page.evaluate(() => window.FORMATION_REPORT.t.length);
  // One colour per UAV: each marker's centre pixel is its colour, the
  // colour of its line in the altitude chart (alive UAVs).
  let s = await at(10);
  const ids = await page.evaluate(() => window.FORMATION_REPORT.uavs.map((u) => u.id));
  let coloured = 0;
  s.last.uavs.forEach((u, k) => {
    if (!u.colour) return;
    const c = ids.indexOf(u.id);
    // (a marker another one is drawn over, in a dense formation, is not read)
    const covered = s.last.uavs.some((v, j) => j > k && Math.hypot(v.x - u.x, v.y - u.y) < 12);
    if (!covered)
      check(hex(s.pixels[k]) === u.colour.toLowerCase(), `${name}: UAV ${u.id}'s marker is drawn in its colour (${hex(s.pixels[k])} vs ${u.colour})`);
    check(String(s.altitudeColours[c]).toLowerCase() === u.colour.toLowerCase(),
          `${name}: UAV ${u.id} has the same colour in the altitude chart (${s.altitudeColours[c]})`);
    ++coloured;
  });
  check(coloured === ids.length, `${name}: every UAV on the map at t = 10 s (${coloured} of ${ids.length})`);
  // Coordinates on both edges, each at its value's place on the grid.
  const xs = s.last.ticks.filter((t) => t.axis === 'x'), ys = s.last.ticks.filter((t) => t.axis === 'y');
  check(xs.length >= 3 && ys.length >= 3, `${name}: coordinates on the axes (${xs.length} on x, ${ys.length} on y)`);
  const dx = (xs[1].px - xs[0].px) / (xs[1].value - xs[0].value), dy = (ys[1].py - ys[0].py) / (ys[1].value - ys[0].value);
  check(Math.abs(dx + dy) < 1e-6 * Math.abs(dx) && dx > 0, `${name}: one scale on both axes, y up (${dx}, ${dy} px/m)`);
  // Labels that do not collide.
  const boxes = s.last.labels;
  let overlaps = 0;
  for (let i = 0; i < boxes.length; ++i)
    for (let j = i + 1; j < boxes.length; ++j) {
      const a = boxes[i], b = boxes[j];
      if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) ++overlaps;
    }
  check(boxes.length >= Math.min(ids.length, 6) && overlaps === 0,
        `${name}: ${boxes.length} labels, none over another (${overlaps} overlaps)`);
  // Every active threat is named, through the same placer.
  const active = await page.evaluate(() => {
    const D = window.FORMATION_REPORT, t = D.t[10];
    return D.threat_versions[0].threats.filter((th) => th.appear <= t + 1e-9 && (th.disappear == null || t < th.disappear - 1e-9))
      .map((th) => th.id);
  });
  const named = boxes.filter((b) => b.threat).map((b) => b.text.split(' ')[0]);
  check(active.every((id) => named.includes(id)), `${name}: every active threat named on the map (${named.join(', ')})`);
  // The wheel zooms in about the pointer; a double click fits again.
  const box = await page.locator('#map').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  for (let k = 0; k < 4; ++k) await page.mouse.wheel(0, -100);
  const zoomed = await state();
  check(zoomed.span < 0.7 * s.span, `${name}: the wheel zooms in (${s.span.toFixed(0)} m -> ${zoomed.span.toFixed(0)} m wide)`);
  await page.mouse.dblclick(box.x + box.width / 2, box.y + box.height / 2);
  check(Math.abs((await state()).span - s.span) < 1e-6 * s.span, `${name}: a double click shows the whole mission again`);
  // Follow a UAV: it stays in the middle as the time moves.
  const followed = ids[Math.min(2, ids.length - 1)];
  await page.locator('#follow').selectOption(String(followed));
  for (const step of [20, 40]) {
    const f = await at(step);
    const u = f.last.uavs.find((v) => v.id === followed);
    check(u && Math.abs(u.x - f.width / 2) < 2 && Math.abs(u.y - f.height / 2) < 2,
          `${name}: following UAV ${followed}, it is in the middle at step ${step} (${u && u.x.toFixed(1)}, ${u && u.y.toFixed(1)})`);
  }
  await page.locator('#follow').selectOption('');
  await page.mouse.dblclick(box.x + box.width / 2, box.y + box.height / 2);
  // The events list holds the threat map's changes, and a fault is marked
  // on the map with what and when.
  const events = await page.locator('#events').textContent();
  const windows = await page.evaluate(() => {
    const D = window.FORMATION_REPORT, end = D.t[D.t.length - 1];
    return D.threat_versions[0].threats.filter((th) => th.appear > 0 && th.appear <= end)
      .map((th) => `${th.kind} ${th.id} appears`);
  });
  for (const w of windows) check(events.includes(w), `${name}: the events list says '${w}'`);
  const kills = await page.evaluate(() => window.FORMATION_REPORT.markers.filter((m) => m.kind === 'kill').length);
  check(name !== 'paper' || kills > 0, `${name}: the killed UAV has a marker (${kills})`);
  if (kills > 0) {
    const last = (await at(K0 - 1)).last;
    check(last.markers.some((m) => m.kind === 'kill') && last.labels.some((l) => /^kill \d+ @ /.test(l.text)),
          `${name}: the kill is marked and labelled on the map (${last.labels.map((l) => l.text).join(', ')})`);
  }
  // Screenshots of the map at three times.
  const K = await page.evaluate(() => window.FORMATION_REPORT.t.length);
  for (const step of [Math.floor(K / 10), Math.floor(K / 2), K - 1]) {
    await at(step);
    await page.locator('#map').screenshot({ path: path.join(shots, `report-${name}-map-${step}.png`) });
  }
}

// The 3D view (scene3d.js) as drawn: what it put where (Scene3D.last),
// read back against the WebGL canvas's own pixels.
async function check3d(page, name) {
  const at = async (step) => {
    await page.locator('#step').fill(String(step));
    await page.locator('#step').dispatchEvent('input');
    return page.evaluate(() => {
      const { scene } = window.FORMATION_PAGE;
      const c = document.getElementById('scene3d');
      const copy = document.createElement('canvas');
      copy.width = c.width; copy.height = c.height;
      const g = copy.getContext('2d');
      g.drawImage(c, 0, 0);
      const pixel = (x, y) => Array.from(g.getImageData(Math.round(x), Math.round(y), 1, 1).data.slice(0, 3));
      const D = window.FORMATION_REPORT;
      const data = g.getImageData(0, 0, c.width, c.height).data;
      let inked = 0;
      for (let i = 0; i < data.length; i += 4) if (Math.abs(data[i] - 247) + Math.abs(data[i + 1] - 249) + Math.abs(data[i + 2] - 252) > 30) ++inked;
      return { last: scene.last, pixels: scene.last.uavs.map((u) => pixel(u.x, u.y)), inked: inked / (c.width * c.height),
               colours: D.uavs.map((_, k) => FormationMap.uavColour(k)), ids: D.uavs.map((u) => u.id),
               width: c.width, height: c.height };
    });
  };
  const expected = (step) => page.evaluate((i) => {
    const D = window.FORMATION_REPORT, t = D.t[i];
    let version = D.threat_versions[0];
    for (const v of D.threat_versions) if (v.from == null || v.from <= t + 1e-9) version = v;
    const active = version.threats.filter((th) => th.appear <= t + 1e-9 && (th.disappear == null || t < th.disappear - 1e-9));
    return { mountains: active.filter((th) => th.kind === 'mountain').length,
             domes: active.filter((th) => th.kind !== 'mountain').length,
             flown: D.uavs.map((_, c) => D.per_uav.x[c].slice(0, i + 1).filter((v) => v != null).length) };
  }, step);
  check(await page.evaluate(() => window.FORMATION_PAGE.scene !== null), `${name}: the 3D view is drawn (WebGL)`);
  const K = await page.evaluate(() => window.FORMATION_REPORT.t.length);
  const hex = (rgb) => '#' + rgb.map((v) => v.toString(16).padStart(2, '0')).join('');
  const near = (rgb, colour) => {
    const want = [1, 3, 5].map((k) => parseInt(colour.slice(k, k + 2), 16));
    return rgb.every((v, k) => Math.abs(v - want[k]) <= 4);
  };
  for (const step of [Math.floor(K / 10), Math.floor(K / 2), K - 1]) {
    const s = await at(step), want = await expected(step);
    check(s.inked > 0.2, `${name}: 3D at step ${step}: ${(100 * s.inked).toFixed(1)} % of its pixels drawn`);
    check(s.last.mountains === want.mountains && s.last.domes === want.domes,
          `${name}: 3D at step ${step}: the active threats, ${s.last.mountains} mountains and ${s.last.domes} domes ` +
          `(${want.mountains} and ${want.domes} active)`);
    check(s.last.tracks.every((n, c) => n === want.flown[c]),
          `${name}: 3D at step ${step}: each track drawn up to the step (${s.last.tracks.join(' ')} points)`);
    // Each UAV's marker (drawn over everything) is its colour at its
    // projected centre, unless another marker covers it.
    let seen = 0;
    s.last.uavs.forEach((u, k) => {
      const inside = u.visible && u.x >= 0 && u.y >= 0 && u.x < s.width && u.y < s.height;
      const covered = s.last.uavs.some((v, j) => j > k && Math.hypot(v.x - u.x, v.y - u.y) < 11);
      if (!inside || covered) return;
      const alive = near(s.pixels[k], s.colours[u.index]) || near(s.pixels[k], '#bbbbbb');
      check(alive, `${name}: 3D at step ${step}: UAV ${s.ids[u.index]}'s marker in its colour (${hex(s.pixels[k])} vs ${s.colours[u.index]})`);
      ++seen;
    });
    check(seen >= Math.min(3, s.last.uavs.length), `${name}: 3D at step ${step}: ${seen} markers read back`);
    await page.locator('#scene3d').screenshot({ path: path.join(shots, `report-${name}-3d-${step}.png`) });
  }
  // A drag orbits, the wheel zooms, a double click returns.
  const box = await page.locator('#scene3d').boundingBox();
  const before = await at(K - 1);
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  const turned = await at(K - 1);
  check(Math.abs(turned.last.azimuth - before.last.azimuth) > 0.5 &&
        turned.last.uavs.some((u, k) => Math.hypot(u.x - before.last.uavs[k].x, u.y - before.last.uavs[k].y) > 20),
        `${name}: 3D: a drag orbits the view (azimuth ${before.last.azimuth.toFixed(2)} -> ${turned.last.azimuth.toFixed(2)})`);
  for (let k = 0; k < 4; ++k) await page.mouse.wheel(0, -100);
  const zoomed = await at(K - 1);
  check(zoomed.last.distance < 0.7 * turned.last.distance, `${name}: 3D: the wheel zooms in (${turned.last.distance.toFixed(0)} m -> ${zoomed.last.distance.toFixed(0)} m)`);
  await page.mouse.dblclick(box.x + box.width / 2, box.y + box.height / 2);
  const home = await at(K - 1);
  check(Math.abs(home.last.distance - before.last.distance) < 1e-6 * before.last.distance &&
        Math.abs(home.last.azimuth - before.last.azimuth) < 1e-9, `${name}: 3D: a double click shows the whole mission again`);
}

async function checkReport(browser, dir, name, uavs) {
  const { context, page, problems } = await watchedPage(browser, null);
  await page.goto('file://' + path.join(dir, 'report.html'));
  await page.waitForSelector('body[data-ready="true"]', { timeout: 20000 });
  for (const id of CHARTS) check((await page.locator(`#${id} canvas`).count()) > 0, `${name}: chart ${id} drawn`);
  const seen = await page.evaluate(() => window.FORMATION_REPORT.uavs.length);
  check(seen === uavs, `${name}: the page holds the scenario's ${uavs} UAVs (${seen})`);
  // The map is drawn: many pixels differ from its background.
  const inked = await page.evaluate(() => {
    const c = document.getElementById('map'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 251) + Math.abs(d[i + 1] - 251) + Math.abs(d[i + 2] - 247) > 30) ++n;
    return n / (c.width * c.height);
  });
  check(inked > 0.05, `${name}: the map is drawn (${(100 * inked).toFixed(1)} % of its pixels inked)`);
  // The slider moves the map to another time.
  await page.locator('#step').fill('10');
  await page.locator('#step').dispatchEvent('input');
  check((await page.locator('#stepLabel').textContent()).startsWith('t = 10.0'), `${name}: the slider shows t = 10 s`);
  fs.mkdirSync(shots, { recursive: true });
  await checkMap(page, name);
  await check3d(page, name);
  await page.screenshot({ path: path.join(shots, `report-${name}.png`), fullPage: true });
  check(problems.length === 0, `${name}: no error and no network request (${problems.join('; ') || 'none'})`);
  await context.close();
}

(async () => {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'formation-report-page-'));
  let browser;
  try {
    // The paper mission with UAV 6 killed at 20 s: a fault marker and events.
    const paper = path.join(work, 'paper'), paperFile = path.join(work, 'paper-kill.yaml');
    const text = fs.readFileSync(path.join(root, 'deploy/scenarios/paper-six-uav.yaml'), 'utf8');
    check(/^faults: \[\]$/m.test(text), 'the paper scenario has an empty faults list to fill');
    fs.writeFileSync(paperFile, text.replace(/^faults: \[\]$/m, 'faults: [{at: 20, kind: kill_uav, uavs: [6]}]'));
    execFileSync(bin('formation_reference'), ['--scenario', paperFile, '--out', paper], { stdio: 'inherit' });
    const big = path.join(work, 'gen24.yaml'), bigOut = path.join(work, 'gen24');
    execFileSync(bin('formation_scenario'), ['--uavs', '24', '--duration', '60', '--out', big], { stdio: 'inherit' });
    execFileSync(bin('formation_reference'), ['--scenario', big, '--policy', 'distributed', '--out', bigOut], { stdio: 'inherit' });
    browser = await launch();
    await checkReport(browser, paper, 'paper', 6);
    await checkReport(browser, bigOut, 'generated-24', 24);
    console.log('report pages: all checks passed');
  } finally {
    if (browser) await browser.close();
    fs.rmSync(work, { recursive: true, force: true });
  }
})().catch((e) => { console.error('FAILED: ' + e.message); process.exit(1); });
