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
  await page.screenshot({ path: path.join(shots, `report-${name}.png`), fullPage: true });
  check(problems.length === 0, `${name}: no error and no network request (${problems.join('; ') || 'none'})`);
  await context.close();
}

(async () => {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'formation-report-page-'));
  let browser;
  try {
    const paper = path.join(work, 'paper');
    execFileSync(bin('formation_reference'), ['--scenario', path.join(root, 'deploy/scenarios/paper-six-uav.yaml'), '--out', paper],
                 { stdio: 'inherit' });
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
