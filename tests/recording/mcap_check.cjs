// Reads a run's run.mcap back with @mcap/core (CRCs checked) and checks it
// against the run's own files (docs/recording.md):
//  - every channel is JSON with a JSON schema; a foxglove.* schema is
//    exactly @foxglove/schemas' one, and every message validates against
//    its channel's schema (ajv);
//  - one pose per UAV per row of trajectory.csv, at its position, and as
//    many LocationFix, which put UAV 1's first row where the origin says;
//  - one Log per line of events.csv;
//  - the threat scenes hold exactly the threats active at their times.
//
//   node mcap_check.cjs SOURCE_DIR RUN_DIR LAT,LON,ALT
'use strict';
const fs = require('fs');
const path = require('path');
const assert = require('assert');

const [source, run, originText] = process.argv.slice(2);
if (!source || !run || !originText) {
  process.stderr.write('usage: mcap_check.cjs SOURCE_DIR RUN_DIR LAT,LON,ALT\n');
  process.exit(2);
}
const modules = path.resolve(source, 'build-web', 'node_modules');
const {csv, readMcap, validateAll} = require('./mcap_read.cjs');
const [lat0, lon0, alt0] = originText.split(',').map(Number);

const trajectory = csv(path.join(run, 'trajectory.csv'));
const events = csv(path.join(run, 'events.csv'));

// Schemas and every message against them.
const recording = readMcap(path.join(run, 'run.mcap'), modules);
const {schemas, channels, byTopic} = recording;
const validated = validateAll(recording, modules, ['formation.Connectivity']);
const topicSchema = (topic) => schemas.get([...channels.values()].find((c) => c.topic === topic).schemaId).name;

// Poses and fixes, one per trajectory row, at the row's position.
const ids = [...new Set(trajectory.map((r) => Number(r.id)))];
for (const id of ids) {
  const rows = trajectory.filter((r) => Number(r.id) === id);
  const poses = byTopic.get(`/uav${id}/pose`) || [];
  assert.strictEqual(topicSchema(`/uav${id}/pose`), 'foxglove.PoseInFrame');
  assert.strictEqual(poses.length, rows.length, `UAV ${id}: one pose per row of trajectory.csv`);
  rows.forEach((row, i) => {
    const p = poses[i];
    assert.ok(Math.abs(p.t - Number(row.t)) < 1e-6, `UAV ${id}: pose ${i} at ${p.t}, row at ${row.t}`);
    for (const [axis, column] of [['x', 'px'], ['y', 'py'], ['z', 'pz']])
      assert.ok(Math.abs(p.message.pose.position[axis] - Number(row[column])) <= 0.006,
                `UAV ${id} at t ${row.t}: ${axis} ${p.message.pose.position[axis]}, trajectory.csv ${row[column]}`);
    const q = p.message.pose.orientation;
    const psi = 2 * Math.atan2(q.z, q.w);
    assert.ok(Math.abs(Math.atan2(Math.sin(psi - Number(row.psi)), Math.cos(psi - Number(row.psi)))) < 1e-3,
              `UAV ${id} at t ${row.t}: heading`);
  });
  const fixes = byTopic.get(`/uav${id}/location`) || [];
  assert.strictEqual(topicSchema(`/uav${id}/location`), 'foxglove.LocationFix');
  assert.strictEqual(fixes.length, rows.length, `UAV ${id}: one LocationFix per row`);
}
// UAV 1 starts at (0, 0, 2000): straight above the origin. Each later
// fix lies at the horizontal distance from the first that the scenario
// frame gives (haversine on a sphere of the local radius: well under 1 m
// over a few km).
const first = trajectory.find((r) => Number(r.id) === 1);
const fix0 = byTopic.get('/uav1/location')[0].message;
assert.ok(Math.abs(fix0.latitude - lat0 - 0) < 1e-7 + Math.abs(Number(first.py)) * 1e-5, 'latitude at the origin');
assert.ok(Math.abs(fix0.longitude - lon0) < 1e-7 + Math.abs(Number(first.px)) * 1e-5, 'longitude at the origin');
assert.ok(Math.abs(fix0.altitude - (alt0 + Number(first.pz))) < 0.01, `altitude ${fix0.altitude}`);
const R = 6371000;
const haversine = (a, b) => {
  const r = Math.PI / 180, dl = (b.latitude - a.latitude) * r, dn = (b.longitude - a.longitude) * r;
  const h = Math.sin(dl / 2) ** 2 + Math.cos(a.latitude * r) * Math.cos(b.latitude * r) * Math.sin(dn / 2) ** 2;
  return 2 * R * Math.asin(Math.sqrt(h));
};
const rows1 = trajectory.filter((r) => Number(r.id) === 1);
const last = rows1.length - 1;
const planar = Math.hypot(Number(rows1[last].px) - Number(first.px), Number(rows1[last].py) - Number(first.py));
const along = haversine(fix0, byTopic.get('/uav1/location')[last].message);
assert.ok(Math.abs(along - planar) < 0.005 * planar + 1, `UAV 1 flew ${planar} m in the frame, ${along} m on the map`);

// Events.
assert.strictEqual((byTopic.get('/events') || []).length, events.length, 'one Log per line of events.csv');
assert.ok(events.length > 0, 'the run has events to record');

// Threat scenes: the threats threats.json (the station's log of the map)
// has active at each scene's time; every scene replaces the previous one.
const scenes = byTopic.get('/threats');
assert.ok(scenes && scenes.length >= 1, 'a threat scene');
const versions = JSON.parse(fs.readFileSync(path.join(run, 'threats.json'), 'utf8')).versions;
for (const {t, message} of scenes) {
  let version = versions[0];
  for (const v of versions) if (v.from_t === null || v.from_t <= t + 1e-9) version = v;
  const active = version.threats
                     .filter((th) => th.appear_at <= t && (th.disappear_at === null || t < th.disappear_at))
                     .map((th) => th.id).sort();
  assert.deepStrictEqual(message.entities.map((e) => e.id).sort(), active, `the threats active at t = ${t}`);
  assert.strictEqual(message.deletions[0].type, 1, 'a scene replaces the previous one');
}
const steps = new Set(trajectory.map((r) => r.t)).size;
for (const topic of ['/formation', '/backbone', '/jamming', '/connectivity'])
  assert.strictEqual((byTopic.get(topic) || []).length, steps, `${topic}: one message per step`);

console.log(`mcap_check: ${channels.size} channels, ${validated} messages valid against their schemas; ` +
            `${ids.length} UAVs x ${rows1.length} poses and fixes at trajectory.csv's positions; ` +
            `${events.length} events; ${scenes.length} threat scenes (at t = ${scenes.map((s) => s.t).join(', ')})`);
