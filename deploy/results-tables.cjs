// Renders the runs of deploy/paper-tables.sh as docs/results.md and CSVs.
// Usage: node results-tables.cjs RUNS_DIR RESULTS_MD DATA_DIR "ENERGY..." "SHARE..." "EXPOSURE..."
'use strict';
const fs = require('fs');
const path = require('path');
const os = require('os');
const { execFileSync } = require('child_process');

const [runs, md, data, energyList, shareList, exposureList] = process.argv.slice(2);
const energies = energyList.split(' '), shares = shareList.split(' '), exposures = exposureList.split(' ');
const read = (name) => JSON.parse(fs.readFileSync(path.join(runs, name, 'results.json'), 'utf8'));
const f = (v, d = 3) => (v == null ? '–' : Number(v).toFixed(d));
const lines = [];
const csv = (file, header, rows) => fs.writeFileSync(path.join(data, file), [header, ...rows.map((r) => r.join(','))].join('\n') + '\n');

const SCENARIOS = {
  'paper-six-uav': 'paper scenario (links and separation slack)',
  'paper-radio-1700': 'paper threats, 1700 m radio (links bind at times)',
  'stretched': 'slots wider than the 1000 m radio, no threats (links bind at every step)',
  'crossing': 'four UAVs crossing, d_min 100 m, no threats (separation binds)',
  'crossing-radio-600': 'crossing with a 600 m radio (separation and links bind)',
};
const POLICIES = ['distributed', 'formation', 'naive', 'no-links', 'no-jamming'];
const NAMES = { distributed: 'distributed (agents, in process)', formation: 'centralized (joint solve)', naive: 'naive (slots, no threats, no links)',
                'no-links': 'ablation: no link rows', 'no-jamming': 'ablation: no jamming' };
const ablationRows = [];
// Where and when the tables were made: a figure is only comparable with others of the same run.
const commit = (() => {
  try { return execFileSync('git', ['-C', path.join(__dirname, '..'), 'rev-parse', '--short', 'HEAD'], { encoding: 'utf8' }).trim(); }
  catch (e) { return 'unknown'; }
})();
const cpu = (os.cpus()[0] || { model: 'unknown CPU' }).model.trim();
lines.push(`Generated ${new Date().toISOString().slice(0, 10)} by \`deploy/paper-tables.sh\` at commit ${commit}, ` +
           `on ${os.cpus().length} cores (${cpu}), ${Math.round(os.totalmem() / 2 ** 30)} GiB, ${os.type()} ${os.release()}.`, '');
lines.push('## Ablations', '');
for (const [s, title] of Object.entries(SCENARIOS)) {
  lines.push(`### ${s}: ${title}`, '');
  lines.push('| run | P_r | P_m | energy [MJ] | min separation [m] | connected | λ2 min | disconnected [s] | link breaks | terrain clearance min [m] | safety |');
  lines.push('|---|---|---|---|---|---|---|---|---|---|---|');
  for (const p of POLICIES) {
    const r = read(`ablation-${s}-${p}`);
    const dt = r.steps ? r.sim_time_s / r.steps : 1;
    const safety = r.safety.ok ? 'ok' : 'VIOLATED: ' + r.safety.violations.map((v) => v.what).join('; ');
    lines.push(`| ${NAMES[p]} | ${f(r.p_r.overall)} | ${f(r.p_m.overall)} | ${f(r.energy_j / 1e6, 4)} | ${f(r.min_separation_m, 1)} | ` +
               `${f(r.connected_fraction)} | ${f(r.lambda2_min, 2)} | ${f(r.disconnected_steps * dt, 0)} | ${r.link_breaks} | ` +
               `${f(r.terrain_clearance_min_m, 1)} | ${safety} |`);
    ablationRows.push([s, p, r.p_r.overall, r.p_m.overall, r.energy_j, r.min_separation_m, r.connected_fraction, r.lambda2_min,
                       r.disconnected_steps * dt, r.link_breaks, r.terrain_clearance_min_m, r.safety.ok ? 1 : 0]);
  }
  lines.push('');
}
csv('results-ablations.csv', 'scenario,run,p_r,p_m,energy_j,min_separation_m,connected_fraction,lambda2_min,disconnected_s,link_breaks,terrain_clearance_min_m,safe', ablationRows);

const nonDominated = (points) => {
  for (const p of points)
    p.front = !points.some((q) => q !== p && q.energy <= p.energy && q.exposure <= p.exposure && (q.energy < p.energy || q.exposure < p.exposure));
};
const meanSpeed = (name) => {
  const rows = fs.readFileSync(path.join(runs, name, 'trajectory.csv'), 'utf8').trim().split('\n').slice(1);
  return rows.reduce((a, l) => a + Number(l.split(',')[6]), 0) / rows.length;
};
const pointOf = (r) => ({ energy: r.energy_j, pr: r.p_r.overall, pm: r.p_m.overall, exposure: (r.p_r.overall + r.p_m.overall) / 2,
                         rms: r.tracking_rms_m, safe: r.safety.ok });
lines.push('## Pareto front: energy against exposure', '');
lines.push('Two sweeps on the paper scenario, centralized, each point a whole mission: the energy model as the only speed cost ' +
           '(weights.speed = 0) with its weight swept, and at an energy weight of 0.3 the missile exposure\'s weight swept ' +
           '(default 1). Non-dominated: no other point of either sweep has both less energy and less exposure.', '');
lines.push('| sweep | weight | energy [MJ] | mean speed [m/s] | P_r | P_m | exposure (P_r + P_m)/2 | tracking RMS [m] | safety | non-dominated |');
lines.push('|---|---|---|---|---|---|---|---|---|---|');
const front = [
  ...energies.map((w) => Object.assign({ sweep: 'energy', w: Number(w), v: meanSpeed(`front-${w}`) }, pointOf(read(`front-${w}`)))),
  ...exposures.map((m) => Object.assign({ sweep: 'exposure', w: Number(m), v: meanSpeed(`expo-${m}`) }, pointOf(read(`expo-${m}`)))),
];
nonDominated(front);
for (const p of front)
  lines.push(`| ${p.sweep === 'energy' ? 'weights.energy [per J]' : 'weights.missile_exposure'} | ${p.w} | ${f(p.energy / 1e6, 4)} | ` +
             `${f(p.v, 2)} | ${f(p.pr)} | ${f(p.pm)} | ${f(p.exposure)} | ${f(p.rms, 0)} | ${p.safe ? 'ok' : 'VIOLATED'} | ${p.front ? 'yes' : ''} |`);
lines.push('');
csv('results-front.csv', 'weight,sweep,energy_j,p_r,exposure,p_m,tracking_rms_m,non_dominated',
    front.map((p) => [p.w, p.sweep, p.energy, p.pr, p.exposure, p.pm, p.rms, p.front ? 1 : 0]));
lines.push('## Pareto sweeps over the role weights', '');
const roleRows = [];
for (const s of ['paper-six-uav', 'paper-radio-1700']) {
  lines.push(`### ${s}`, '');
  lines.push('| jammers\' share | reconnaissance share | energy [MJ] | P_r | P_m | exposure (P_r + P_m)/2 | tracking RMS [m] | non-dominated |');
  lines.push('|---|---|---|---|---|---|---|---|');
  const points = shares.map((a) => Object.assign({ a: Number(a) }, pointOf(read(`roles-${s}-${a}`))));
  nonDominated(points);
  for (const p of points) {
    lines.push(`| ${f(p.a, 2)} | ${f(1 - p.a, 2)} | ${f(p.energy / 1e6, 4)} | ${f(p.pr)} | ${f(p.pm)} | ${f(p.exposure)} | ${f(p.rms, 0)} | ${p.front ? 'yes' : ''} |`);
    roleRows.push([s, p.a, 1 - p.a, p.energy, p.pr, p.exposure, p.pm, p.rms, p.front ? 1 : 0]);
  }
  lines.push('');
}
csv('results-roles.csv', 'scenario,jammer_share,recon_share,energy_j,p_r,exposure,p_m,tracking_rms_m,non_dominated', roleRows);

lines.push('## Effort or energy', '');
lines.push('| speed cost | P_r | P_m | energy [MJ] | mean speed [m/s] | tracking RMS [m] | min separation [m] | safety |');
lines.push('|---|---|---|---|---|---|---|---|');
const COSTS = { 'cost-quadratic': 'paper: 10⁻⁴ v² (default)', 'cost-none': 'none (weights.speed = 0)',
                'cost-energy': 'energy model, 2.63·10⁻³ per J (slope of the v² term at 40 m/s)',
                'cost-energy-strong': 'energy model, 10⁻² per J' };
const costRows = [];
for (const [name, title] of Object.entries(COSTS)) {
  const r = read(name);
  // Mean airspeed from the trajectory: the energy model's optimum is (c2 / 3 c1)^¼.
  const rows = fs.readFileSync(path.join(runs, name, 'trajectory.csv'), 'utf8').trim().split('\n').slice(1);
  const v = rows.map((l) => Number(l.split(',')[6]));
  const mean = v.reduce((a, b) => a + b, 0) / v.length;
  lines.push(`| ${title} | ${f(r.p_r.overall)} | ${f(r.p_m.overall)} | ${f(r.energy_j / 1e6, 4)} | ${f(mean, 2)} | ${f(r.tracking_rms_m, 0)} | ` +
             `${f(r.min_separation_m, 1)} | ${r.safety.ok ? 'ok' : 'VIOLATED'} |`);
  costRows.push([name, r.p_r.overall, r.p_m.overall, r.energy_j, mean, r.tracking_rms_m, r.min_separation_m]);
}
lines.push('');
csv('results-cost.csv', 'run,p_r,p_m,energy_j,mean_speed_mps,tracking_rms_m,min_separation_m', costRows);

// The hand-written parts of docs/results.md stay; the generated block between the marks is replaced.
const BEGIN = '<!-- generated by deploy/paper-tables.sh: begin -->', END = '<!-- generated by deploy/paper-tables.sh: end -->';
const block = `${BEGIN}\n${lines.join('\n')}\n${END}`;
let text = fs.existsSync(md) ? fs.readFileSync(md, 'utf8') : `# Results\n\n${BEGIN}\n${END}\n`;
if (!text.includes(BEGIN) || !text.includes(END)) text += `\n${BEGIN}\n${END}\n`;
text = text.slice(0, text.indexOf(BEGIN)) + block + text.slice(text.indexOf(END) + END.length);
fs.writeFileSync(md + '.tmp', text);
fs.renameSync(md + '.tmp', md);
