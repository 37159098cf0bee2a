// Reads a recording made live from DDS (formation_record, then
// tools/mcap/record-mcap.cjs) back with @mcap/core (CRCs checked) and
// checks it against the run's own files (docs/recording.md, "Recorded live"):
//  - every channel is JSON with a JSON schema; a foxglove.* schema is
//    exactly @foxglove/schemas' own, and every message validates against
//    its channel's schema (ajv);
//  - each UAV's poses are one per step, at its row of trajectory.csv, over
//    the steps the recording holds: every alive row of the mission
//    (`complete`), or, for a secure real-time mission the recorder joins
//    while the handshakes run, every step from its first to the end, at
//    least `--min-steps` of them;
//  - each UAV has plans (from the rounds, whoever they were addressed to)
//    and its planner's figures per step;
//  - the threat scenes hold the threats threats.json has active.
//
//   node live_check.cjs SOURCE_DIR RUN_DIR LIVE.mcap complete|from-first [MIN_STEPS]
'use strict';
const fs = require('fs');
const path = require('path');
const assert = require('assert');

const [source, run, file, mode, minText] = process.argv.slice(2);
if (!source || !run || !file || !['complete', 'from-first'].includes(mode)) {
  process.stderr.write('usage: live_check.cjs SOURCE_DIR RUN_DIR LIVE.mcap complete|from-first [MIN_STEPS]\n');
  process.exit(2);
}
const modules = path.resolve(source, 'build-web', 'node_modules');
const {csv, readMcap, validateAll} = require('./mcap_read.cjs');

const trajectory = csv(path.join(run, 'trajectory.csv'));
const recording = readMcap(file, modules);
const {channels, byTopic} = recording;
const validated = validateAll(recording, modules, ['formation.Connectivity', 'formation.Planning']);

const dt = Number(trajectory.find((r) => Number(r.t) > 0).t);
const ids = [...new Set(trajectory.map((r) => Number(r.id)))];
const minSteps = Number(minText || 1);
let poses = 0, plans = 0;
for (const id of ids) {
  const rows = new Map(trajectory.filter((r) => Number(r.id) === id && r.alive === '1').map((r) => [Math.round(Number(r.t) / dt), r]));
  const got = byTopic.get(`/uav${id}/pose`) || [];
  const steps = got.map((p) => Math.round(p.t / dt));
  assert.strictEqual(new Set(steps).size, steps.length, `UAV ${id}: one pose per step`);
  got.forEach((p, i) => {
    const row = rows.get(steps[i]);
    assert.ok(row, `UAV ${id}: a pose at step ${steps[i]}, where trajectory.csv has no alive row`);
    for (const [axis, column] of [['x', 'px'], ['y', 'py'], ['z', 'pz']])
      assert.ok(Math.abs(p.message.pose.position[axis] - Number(row[column])) <= 1e-6 * Math.max(1, Math.abs(Number(row[column]))),
                `UAV ${id} at step ${steps[i]}: ${axis} ${p.message.pose.position[axis]}, trajectory.csv ${row[column]}`);
  });
  const alive = [...rows.keys()].sort((a, b) => a - b);
  const want = mode === 'complete' ? alive : alive.filter((s) => s >= Math.min(...steps));
  assert.ok(want.every((s) => steps.includes(s)), `UAV ${id}: a pose at every step ${mode === 'complete' ? '' : 'from the first recorded '}` +
            `(${steps.length} of ${want.length}; missing ${want.filter((s) => !steps.includes(s)).slice(0, 5).join(' ')})`);
  assert.ok(steps.length >= Math.min(minSteps, alive.length), `UAV ${id}: ${steps.length} steps recorded, at least ${minSteps} asked`);
  poses += steps.length;
  const planned = byTopic.get(`/uav${id}/plan`) || [];
  assert.ok(planned.length >= 0.9 * steps.length && planned.every((p) => p.message.poses.length > 1),
            `UAV ${id}: its plans (${planned.length} for ${steps.length} steps)`);
  plans += planned.length;
  const figures = byTopic.get(`/uav${id}/planning`) || [];
  assert.ok(figures.length >= 0.9 * steps.length && figures.some((f) => f.message.solve_ms > 0),
            `UAV ${id}: its planner's figures per step (${figures.length})`);
}

const scenes = byTopic.get('/threats');
assert.ok(scenes && scenes.length >= 1, 'a threat scene');
const versions = JSON.parse(fs.readFileSync(path.join(run, 'threats.json'), 'utf8')).versions;
for (const {t, message} of scenes) {
  let version = versions[0];
  for (const v of versions) if (v.from_t === null || v.from_t <= t + 1e-9) version = v;
  const active = version.threats.filter((th) => th.appear_at <= t && (th.disappear_at === null || t < th.disappear_at))
                     .map((th) => th.id).sort();
  assert.deepStrictEqual(message.entities.map((e) => e.id).sort(), active, `the threats active at t = ${t}`);
}
const events = (byTopic.get('/events') || []).map((e) => e.message.message);
assert.ok(events.includes('stop'), `the station's stop is among the events (${events.join('; ')})`);

console.log(`live_check: ${channels.size} channels, ${validated} messages valid against their schemas; ` +
            `${poses} poses of ${ids.length} UAVs at trajectory.csv's positions (${mode}); ${plans} plans; ` +
            `${scenes.length} threat scenes; events: ${events.join('; ')}`);
