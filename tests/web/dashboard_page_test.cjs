// The ground station's dashboard in Chromium, on a real six-UAV mission in
// real time (seven processes over DDS, deploy/run-local.sh, 20 s): the
// page loads, shows the scenario's UAVs, follows the steps, and commands
// typed into it land in events.csv: one applied, one refused by the parser
// (with its reason on the page), one refused when applied. A page of another
// origin open in the same browser posts commands (with and without the
// dashboard's secret) and tries to read its state: nothing is applied and
// nothing is read.
// Prints "[ figures ]" lines: the steps the page showed and its lag.
// Usage: node dashboard_page_test.cjs BUILD_DIR
'use strict';
const { spawn } = require('child_process');
const http = require('http');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { launch, watchedPage, check, root } = require('./browser.cjs');

const build = path.resolve(process.argv[2] || path.join(root, 'build'));
const shots = path.join(build, 'tests', 'web-out');
const STEPS = 20;

function csvCells(line) {
  const out = [];
  let cell = '', quoted = false;
  for (let i = 0; i < line.length; ++i) {
    const c = line[i];
    if (quoted) {
      if (c === '"' && line[i + 1] === '"') { cell += '"'; ++i; } else if (c === '"') quoted = false; else cell += c;
    } else if (c === '"') quoted = true; else if (c === ',') { out.push(cell); cell = ''; } else cell += c;
  }
  out.push(cell);
  return out;
}

// Another web page in the operator's browser (its own origin, served here
// on another port) knows the dashboard's address, and even its secret.
async function attackFromAnotherOrigin(browser, dashboard, token) {
  const server = http.createServer((req, res) => { res.writeHead(200, { 'Content-Type': 'text/html' }); res.end('<p>elsewhere</p>'); });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const context = await browser.newContext();
  try {
    const page = await context.newPage();
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    const seen = await page.evaluate(async ({ dashboard, token }) => {
      const out = {};
      const post = async (query, body) => {
        try { await fetch(dashboard + '/api/command' + query, { method: 'POST', mode: 'no-cors', body }); return 'sent'; }
        catch (e) { return 'failed'; }
      };
      out.without = await post('', 'kill 3');
      out.with = await post('?token=' + token, 'kill 4');
      // A form post, the oldest way across origins (text/plain body "kill 5=").
      const form = document.createElement('form');
      form.method = 'POST'; form.enctype = 'text/plain'; form.target = 'sink';
      form.action = dashboard + '/api/command?token=' + token;
      const field = document.createElement('input'); field.name = 'kill 5'; field.value = '';
      form.appendChild(field);
      const sink = document.createElement('iframe'); sink.name = 'sink'; document.body.appendChild(sink);
      document.body.appendChild(form);
      form.submit();
      await new Promise((r) => setTimeout(r, 500));
      try { out.read = await (await fetch(dashboard + '/api/state?token=' + token)).text(); }
      catch (e) { out.read = 'blocked'; }
      return out;
    }, { dashboard, token });
    check(seen.read === 'blocked', `another web page cannot read the dashboard's state (${String(seen.read).slice(0, 60)})`);
    // Its posts may leave the browser (no-cors): the station must refuse them, which events.csv shows at the end.
    console.log(`ok: another web page posted kill 3 (no secret: ${seen.without}) and kill 4 (with the secret: ${seen.with})`);
  } finally {
    await context.close();
    server.close();
  }
}

(async () => {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'formation-dashboard-page-'));
  const scenario = path.join(work, 'paper-20s.yaml'), out = path.join(work, 'out');
  const paper = fs.readFileSync(path.join(root, 'deploy/scenarios/paper-six-uav.yaml'), 'utf8');
  const shortened = paper.replace(/duration:\s*200\b/, `duration: ${STEPS}`);
  if (shortened === paper) throw new Error('paper-six-uav.yaml: no "duration: 200" to shorten');
  fs.writeFileSync(scenario, shortened);
  const mission = spawn(path.join(root, 'deploy/run-local.sh'), [scenario, out, '--realtime'],
                        { env: Object.assign({}, process.env, { FORMATION_BIN_DIR: build }), stdio: ['pipe', 'pipe', 'pipe'],
                          detached: true });
  let log = '';
  mission.stdout.on('data', (d) => { log += d; });
  mission.stderr.on('data', (d) => { log += d; });
  const exited = new Promise((resolve) => mission.on('exit', (code) => resolve(code)));
  let browser;
  try {
    let url = null;
    for (let waited = 0; !url && waited < 30000; waited += 100) {
      const m = log.match(/dashboard (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32})/);
      if (m) url = m[1]; else await new Promise((r) => setTimeout(r, 100));
    }
    check(url != null, `the ground station printed its dashboard address (${url})`);
    browser = await launch();
    const origin = url.replace(/\/\?token=.*$/, '');
    const token = url.replace(/^.*\?token=/, '');
    const { page, problems } = await watchedPage(browser, origin);
    await page.goto(url);
    await page.waitForFunction(() => Number(document.getElementById('status').dataset.step) >= 0, null, { timeout: 30000 });
    const status = await page.locator('#status').textContent();
    check(/UAVs alive 6 of 6/.test(status), `the page shows the scenario's six UAVs ("${status}")`);
    const title = await page.locator('#title').textContent();
    check(/paper-six-uav: mission [0-9a-f]+ on DDS domain \d+ \(realtime\)/.test(title), `the page names mission and domain ("${title}")`);
    // Follow the mission; type three commands on the way.
    const shown = new Set(), lags = [];
    let typed = false, attack = null;
    for (;;) {
      const s = await page.evaluate(() => ({ step: Number(document.getElementById('status').dataset.step),
                                             finished: document.getElementById('status').dataset.finished === 'true' }));
      const state = await page.evaluate(async (t) => (await fetch('api/state', { headers: { Authorization: 'Bearer ' + t } })).json(),
                                        token).catch(() => null);
      if (state && state.start_unix_s > 0) {
        // The newest step the station could have collected by now.
        const newest = Math.floor(Date.now() / 1000 - state.start_unix_s);
        if (newest >= 0 && newest < STEPS && !s.finished) lags.push(Math.max(0, newest - s.step));
      }
      shown.add(s.step);
      if (!typed && s.step >= 4) {
        typed = true;
        for (const [line, expect] of [['cut 1 2', 'queued'], ['kill x', 'refused'], ['kill 99', 'queued']]) {
          await page.locator('#command').fill(line);
          await page.locator('#command').press('Enter');
          await page.waitForFunction((e) => document.getElementById('reply').textContent.startsWith(e), expect, { timeout: 5000 });
          const reply = await page.locator('#reply').textContent();
          check(reply.startsWith(expect), `"${line}" typed into the page: ${reply}`);
        }
        await page.waitForSelector('#events td:text("cut 1 2")', { timeout: 10000 });
        // Beside the following, not in its way: the page must keep polling.
        attack = attackFromAnotherOrigin(browser, origin, token);
        fs.mkdirSync(shots, { recursive: true });
        await page.screenshot({ path: path.join(shots, 'dashboard.png'), fullPage: true });
      }
      if (s.finished || (await Promise.race([exited.then(() => true), new Promise((r) => setTimeout(() => r(false), 200))]))) break;
    }
    if (attack) await attack;
    const code = await exited;
    check(code === 0, `the mission ended with exit code 0 (${code})`);
    const steps = [...shown].filter((k) => k >= 0).length;
    check(steps >= 0.9 * STEPS, `the page followed the mission step by step: ${steps} of ${STEPS} steps shown`);
    lags.sort((a, b) => a - b);
    const within = lags.filter((l) => l <= 1).length;
    console.log(`[ figures ] dashboard: ${steps} of ${STEPS} steps shown; lag behind the station's newest step over ` +
                `${lags.length} samples: median ${lags[Math.floor(lags.length / 2)]}, max ${lags[lags.length - 1]} steps, ` +
                `${within} samples (${(100 * within / lags.length).toFixed(1)} %) within 1 step`);
    const events = fs.readFileSync(path.join(out, 'events.csv'), 'utf8').trim().split('\n').slice(1).map(csvCells);
    const row = (cmd) => events.find((e) => e[3] === cmd);
    check(row('cut 1 2') && row('cut 1 2')[2] === 'dashboard' && row('cut 1 2')[4] === 'applied', 'events.csv: dashboard,"cut 1 2",applied');
    check(row('kill x') && /^refused: dashboard command 2: kill/.test(row('kill x')[4]), `events.csv: "kill x" refused by the parser (${row('kill x') && row('kill x')[4]})`);
    check(row('kill 99') && /^refused: .*no UAV with id 99/.test(row('kill 99')[4]), `events.csv: "kill 99" refused when applied (${row('kill 99') && row('kill 99')[4]})`);
    for (const cmd of ['kill 3', 'kill 4', 'kill 5=', 'kill 5'])
      check(!row(cmd), `events.csv: "${cmd}" from another web page never reached the station`);
    check(problems.length === 0, `no page error and no request off the station (${problems.join('; ') || 'none'})`);
    console.log('dashboard page: all checks passed');
  } finally {
    if (browser) await browser.close();
    if (mission.exitCode === null) {
      try { process.kill(-mission.pid, 'SIGINT'); } catch (e) { /* gone */ }
      await Promise.race([exited, new Promise((r) => setTimeout(r, 10000))]);
    }
    if (process.exitCode) console.log(log);
    fs.rmSync(work, { recursive: true, force: true });
  }
})().catch((e) => { console.error('FAILED: ' + e.message); process.exitCode = 1; });
