#!/usr/bin/env node
// A run as an MCAP recording with Foxglove's schemas (docs/recording.md):
// what report.html draws (formation_report OUTDIR --data FILE), written
// through the MCAP project's own library (@mcap/core), every message JSON
// against the JSON schema of @foxglove/schemas.
//
//   node tools/mcap/export-mcap.cjs DATA.json OUT.mcap [--origin LAT,LON[,ALT]]
//
// --origin places the scenario frame on Earth when the scenario has no
// `origin` key (its east-north-up plane at LAT, LON; ALT the height of
// z = 0 above the WGS 84 ellipsoid); without either there is no
// LocationFix channel. OUT.mcap is written beside itself and renamed into
// place: a failed export leaves no half file.
'use strict';
const fs = require('fs');
const {kFrame, colour, uavColour, time, pose, yaw, entity, text, scene, geodetic, threatEntities, versionAt, sectorEntity,
       writeMcap, InputError, takeOrigin, locationFix} = require('./foxglove.cjs');

// Every message of the recording, by channel, from the report's data.
function messagesOf(data, origin) {
  const steps = data.t, uavs = data.uavs, per = data.per_uav;
  const channels = new Map();  // topic -> {schema, messages: [{t, message}]}
  const add = (topic, schema, t, message) => {
    if (!channels.has(topic)) channels.set(topic, {schema, messages: []});
    channels.get(topic).messages.push({t, message});
  };
  const at = (i, k) => (per.x[k][i] === null ? null : {x: per.x[k][i], y: per.y[k][i], z: per.z[k][i], psi: per.psi[k][i]});
  for (let i = 0; i < steps.length; ++i) {
    const t = steps[i];
    const markers = [];
    uavs.forEach((u, k) => {
      const p = at(i, k);
      if (!p) return;
      add(`/uav${u.id}/pose`, 'foxglove.PoseInFrame', t, {timestamp: time(t), frame_id: kFrame, pose: pose(p.x, p.y, p.z, yaw(p.psi))});
      if (origin) add(`/uav${u.id}/location`, 'foxglove.LocationFix', t, locationFix(origin, t, u.id, p, k));
      const alive = per.role[k][i] !== -1;
      markers.push(entity(t, `uav${u.id}`, {
        spheres: [{pose: pose(p.x, p.y, p.z), size: {x: 60, y: 60, z: 60}, color: uavColour(k, alive ? 1 : 0.3)}],
        texts: [text(p.x, p.y, p.z + 80, `${u.id}`, uavColour(k))],
      }));
    });
    add('/formation', 'foxglove.SceneUpdate', t, scene(t, markers));
    const where = new Map(uavs.map((u, k) => [u.id, at(i, k)]));
    const points = [];
    for (const [a, b] of data.backbone[i] || []) {
      const pa = where.get(a), pb = where.get(b);
      if (pa && pb) points.push({x: pa.x, y: pa.y, z: pa.z}, {x: pb.x, y: pb.y, z: pb.z});
    }
    add('/backbone', 'foxglove.SceneUpdate', t, scene(t, [entity(t, 'backbone', {
      lines: [{type: 2, pose: pose(0, 0, 0), thickness: 2, scale_invariant: true, points, color: colour('#2ca02c', 0.8),
               colors: [], indices: []}],
    })]));
    add('/jamming', 'foxglove.SceneUpdate', t, scene(t, (data.sectors[i] || []).map((s, j) => sectorEntity(t, s, j))));
    add('/connectivity', 'formation.Connectivity', t, {
      t, edges: data.edges[i], components: data.components[i], lambda2: data.lambda2[i],
      min_separation_m: data.min_separation[i], longest_backbone_m: data.longest_backbone[i],
    });
  }
  // The threat map whenever what is active changes: a new version, or a
  // threat of the version in force appearing or disappearing.
  const changes = new Set([0]);
  for (const v of data.threat_versions) {
    if (v.from !== null) changes.add(v.from);
    for (const th of v.threats) {
      changes.add(th.appear);
      if (th.disappear !== null) changes.add(th.disappear);
    }
  }
  const end = steps.length ? steps[steps.length - 1] : 0;
  for (const t of [...changes].filter((t) => t >= 0 && t <= end).sort((a, b) => a - b))
    add('/threats', 'foxglove.SceneUpdate', t, scene(t, threatEntities(t, versionAt(data.threat_versions, t).threats)));
  data.events.forEach((e, i) => {
    const refused = String(e.outcome).startsWith('refused');
    add('/events', 'foxglove.Log', e.t, {
      timestamp: time(e.t), level: refused ? 3 : 2, message: `${e.command}: ${e.outcome}`, name: e.source,
      file: 'events.csv', line: i + 2,
    });
  });
  return channels;
}

async function main(argv) {
  const args = [...argv];
  let origin = takeOrigin(args);
  if (args.length !== 2) throw new InputError('usage: export-mcap.cjs DATA.json OUT.mcap [--origin LAT,LON[,ALT]]');
  const [dataFile, out] = args;
  let data;
  try {
    data = JSON.parse(fs.readFileSync(dataFile, 'utf8'));
  } catch (e) {
    throw new InputError(`${dataFile}: ${e.message}`);
  }
  for (const key of ['t', 'uavs', 'per_uav', 'limits', 'backbone', 'sectors', 'threat_versions', 'events'])
    if (!data || typeof data !== 'object' || !(key in data)) throw new InputError(`${dataFile}: no '${key}' (not formation_report --data output?)`);
  origin = data.origin || origin;
  const channels = messagesOf(data, origin);
  const metadata = new Map([['scenario', String(data.scenario)], ['dt_s', String(data.limits.dt)],
                            ['frame', 'scenario: x east, y north, z up [m]; log time = simulated time from 0']]);
  if (data.results && typeof data.results === 'object')
    for (const key of ['verdict', 'steps', 'min_separation_m', 'collisions', 'cost'])
      if (key in data.results) metadata.set(key, JSON.stringify(data.results[key]));
  const count = await writeMcap(out, channels, metadata, 'uav-formation tools/mcap/export-mcap.cjs');
  process.stdout.write(`export-mcap: ${out}: ${count} messages on ${channels.size} channels` +
                       `${origin ? '' : ' (no origin: no LocationFix)'}\n`);
}

if (require.main === module)
  main(process.argv.slice(2)).catch((e) => {
    process.stderr.write(`export-mcap: ${e.message}\n`);
    process.exitCode = e instanceof InputError ? 2 : 1;
  });
module.exports = {geodetic};
