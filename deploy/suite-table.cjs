// The coordination suite's table (deploy/suite.sh): one row per mission and
// round policy, from the runs' results.json.
// Usage: node deploy/suite-table.cjs OUTDIR MAX_ROUNDS NAME...
'use strict';
const fs = require('fs');
const path = require('path');

const [out, maxRounds, ...names] = process.argv.slice(2);
const read = (name, run) => JSON.parse(fs.readFileSync(path.join(out, name, run, 'results.json'), 'utf8'));
const gap = (x, ref) => `${x >= ref ? '+' : ''}${(100 * (x / ref - 1)).toFixed(2)} %`;
const f3 = (x) => x.toFixed(3);

console.log('| mission | rounds | cost gap | energy gap | P_r (ref) | P_m (ref) | min sep [m] (d_min) | connected (ref) | rounds per step | wall |');
console.log('|---|---|---:|---:|---|---|---|---|---|---:|');
for (const name of names) {
  const ref = read(name, 'reference');
  const scenario = fs.readFileSync(path.join(out, name, 'reference', 'scenario.yaml'), 'utf8');
  const dMin = (scenario.match(/d_min:\s*([0-9.eE+-]+)/) || [])[1] || '?';
  for (const [run, label] of [['fixed-3', '3 fixed'], ['settling', `until settled, ≤ ${maxRounds}`]]) {
    const r = read(name, run);
    const rp = r.rounds_per_step;
    console.log(`| ${name} | ${label} | ${gap(r.cost.total, ref.cost.total)} | ${gap(r.energy_j, ref.energy_j)} | ` +
                `${f3(r.p_r.overall)} (${f3(ref.p_r.overall)}) | ${f3(r.p_m.overall)} (${f3(ref.p_m.overall)}) | ` +
                `${r.min_separation_m.toFixed(1)} (${dMin}) | ${f3(r.connected_fraction)} (${f3(ref.connected_fraction)}) | ` +
                `${rp.mean.toFixed(2)} / ${rp.p99} / ${rp.max} | ${r.wall_s.toFixed(1)} s |`);
  }
}
