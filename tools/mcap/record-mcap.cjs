#!/usr/bin/env node
// A mission recorded live from DDS (tools/formation_record: one JSON line
// per sample) as an MCAP recording with Foxglove's schemas
// (docs/recording.md, "Recorded live"), written through @mcap/core.
//
//   node tools/mcap/record-mcap.cjs LIVE.ndjson OUT.mcap [--origin LAT,LON[,ALT]]
//
// What the wire carries and a run's files do not is here too: each UAV's
// plan as it was flown (the last round of each step) and its planner's
// figures per step (solve time, rounds, holds, guards). Times are the
// mission's simulated time. OUT.mcap is written beside itself and renamed
// into place.
'use strict';
const fs = require('fs');
const {kFrame, colour, uavColour, time, pose, yaw, entity, text, scene, threatEntities, versionAt, writeMcap,
       InputError, takeOrigin, locationFix} = require('./foxglove.cjs');

// A threat sample of the wire as the threat scene draws it (the mountain's
// footprint as the model tests it: formation_report's polygon).
function threatOf(s) {
  const th = {id: s.id, kind: s.kind, x: s.position.x, y: s.position.y, z: s.position.z, appear: s.appear_at,
              disappear: s.disappear_at === null || s.disappear_at >= 1e299 ? null : s.disappear_at};
  if (s.kind === 'mountain') {
    th.height = s.height;
    th.polygon = [];
    for (let k = 0; k < s.sides; ++k) {
      const a = (s.rotation_deg * Math.PI) / 180 + (k * 2 * Math.PI) / s.sides;
      th.polygon.push([th.x + s.radius * Math.cos(a), th.y + s.radius * Math.sin(a)]);
    }
    th.z = 0;
  } else {
    th.range = s.range;
    th.jammed_range = s.kind === 'radar' ? s.jammed_range : 0;
  }
  return th;
}

// Every message of the recording, by channel, from the recorded samples.
function messagesOf(header, samples, origin) {
  const dt = header.dt;
  const index = new Map(header.uavs.map((id, k) => [id, k]));
  const channels = new Map();
  const add = (topic, schema, t, message) => {
    if (!channels.has(topic)) channels.set(topic, {schema, messages: []});
    channels.get(topic).messages.push({t, message});
  };
  // Each UAV's state at the start of each step (round 0, once per step:
  // a state sent again is the same state), its last plan of each step and
  // its report (round −1) with the planner's figures.
  const starts = new Map(), plans = new Map(), reports = new Map();
  const threatSamples = [], commands = [], connectivity = [];
  for (const {topic, sample} of samples) {
    if (topic.endsWith('/state')) {
      if (!index.has(sample.id) || sample.step < 0) continue;
      const key = `${sample.id}/${sample.step}`;
      if (sample.round === 0 && !starts.has(key)) starts.set(key, sample);
      if (sample.round === -1) reports.set(key, sample);
    } else if (topic.endsWith('/round')) {
      const p = sample.plan;
      if (!index.has(p.id) || p.step < 0) continue;
      const key = `${p.id}/${p.step}`;
      const held = plans.get(key);
      if (!held || p.round > held.round) plans.set(key, p);
    } else if (topic === 'formation/threats') threatSamples.push(sample);
    else if (topic === 'formation/commands') commands.push(sample);
    else if (topic === 'formation/connectivity') connectivity.push(sample);
  }
  const byStep = (a, b) => a.step - b.step || a.id - b.id;
  const where = new Map();  // step -> id -> position
  for (const s of [...starts.values()].sort(byStep)) {
    const t = s.step * dt, k = index.get(s.id);
    const p = {x: s.position.x, y: s.position.y, z: s.position.z, psi: s.heading};
    add(`/uav${s.id}/pose`, 'foxglove.PoseInFrame', t, {timestamp: time(t), frame_id: kFrame, pose: pose(p.x, p.y, p.z, yaw(p.psi))});
    if (origin) add(`/uav${s.id}/location`, 'foxglove.LocationFix', t, locationFix(origin, t, s.id, p, k));
    if (!where.has(s.step)) where.set(s.step, new Map());
    where.get(s.step).set(s.id, {...p, alive: s.alive, k});
  }
  for (const [step, uavs] of [...where].sort((a, b) => a[0] - b[0])) {
    const t = step * dt;
    add('/formation', 'foxglove.SceneUpdate', t, scene(t, [...uavs].map(([id, p]) => entity(t, `uav${id}`, {
      spheres: [{pose: pose(p.x, p.y, p.z), size: {x: 60, y: 60, z: 60}, color: uavColour(p.k, p.alive ? 1 : 0.3)}],
      texts: [text(p.x, p.y, p.z + 80, `${id}`, uavColour(p.k))],
    }))));
  }
  for (const p of [...plans.values()].sort(byStep)) {
    const t = p.step * dt;
    add(`/uav${p.id}/plan`, 'foxglove.PosesInFrame', t, {
      timestamp: time(t), frame_id: kFrame, poses: p.positions.map((q) => pose(q.x, q.y, q.z)),
    });
  }
  for (const s of [...reports.values()].sort(byStep)) {
    const g = s.planning, t = s.step * dt;
    add(`/uav${s.id}/planning`, 'formation.Planning', t, {
      t, step: s.step, solve_ms: g.last_solve_ms, rounds: g.last_rounds, status: g.last_status,
      holds: Number(g.holds), guarded: Number(g.guarded), stale: Number(g.stale),
      split_shortfalls: Number(g.split_shortfalls), max_split_shortfall_m: g.max_split_shortfall_m,
    });
  }
  // The backbone the station computed at each step, between the UAVs' positions then.
  for (const c of connectivity.sort((a, b) => a.step - b.step)) {
    const t = c.sim_time, at = where.get(c.step) || new Map();
    const points = [];
    for (const e of c.edges) {
      const a = at.get(e.a), b = at.get(e.b);
      if (a && b) points.push({x: a.x, y: a.y, z: a.z}, {x: b.x, y: b.y, z: b.z});
    }
    add('/backbone', 'foxglove.SceneUpdate', t, scene(t, [entity(t, 'backbone', {
      lines: [{type: 2, pose: pose(0, 0, 0), thickness: 2, scale_invariant: true, points, color: colour('#2ca02c', 0.8),
               colors: [], indices: []}],
    })]));
    add('/connectivity', 'formation.Connectivity', t, {
      t, edges: c.links, components: c.components, lambda2: c.lambda2, min_separation_m: null, longest_backbone_m: null,
    });
  }
  // The threat map: each revision once every threat of it arrived (the
  // station sends the whole map per revision), in force from the first
  // step recorded after it; then a scene whenever what is active changes.
  const revisions = new Map();
  for (const s of threatSamples) {
    if (!revisions.has(s.revision)) revisions.set(s.revision, {size: s.map_size, threats: new Map()});
    revisions.get(s.revision).threats.set(s.order, s);
  }
  const versions = [];
  for (const [revision, r] of [...revisions].sort((a, b) => a[0] - b[0])) {
    if (r.threats.size !== r.size) continue;  // not whole: not drawn
    const threats = [...r.threats.values()].filter((s) => s.active).map(threatOf);
    versions.push({from: versions.length ? revision : null, revision, threats});
  }
  // A revision's time: the step of the first command that names it.
  for (const v of versions.slice(1)) {
    const c = commands.find((c) => c.threat_revision >= v.revision && c.step >= 0);
    v.from = c ? c.step * dt : null;
  }
  const kept = versions.filter((v, i) => i === 0 || v.from !== null);
  if (kept.length) {
    const end = Math.max(0, ...[...where.keys()]) * dt;
    const changes = new Set([0]);
    for (const v of kept) {
      if (v.from !== null) changes.add(v.from);
      for (const th of v.threats) {
        changes.add(th.appear);
        if (th.disappear !== null) changes.add(th.disappear);
      }
    }
    for (const t of [...changes].filter((t) => t >= 0 && t <= end).sort((a, b) => a - b))
      add('/threats', 'foxglove.SceneUpdate', t, scene(t, threatEntities(t, versionAt(kept, t).threats)));
  }
  // The station's commands but the lockstep clock's own (one per step),
  // each once (the station repeats a real-time start until all heard it).
  const logged = new Set();
  for (const c of commands) {
    const key = c.kind === 'start' ? `start ${c.epoch_ns}` : `${c.seq}`;
    if (c.kind === 'step' || logged.has(key)) continue;
    logged.add(key);
    // (a command for no step, the stop among them, at the last step recorded)
    const t = (c.step >= 0 ? c.step : c.kind === 'stop' ? Math.max(0, ...where.keys()) : 0) * dt;
    const what = [c.kind, c.uavs.length ? `uavs ${c.uavs.join(' ')}` : '', c.value ? `value ${c.value}` : ''].filter(Boolean);
    add('/events', 'foxglove.Log', t, {
      timestamp: time(t), level: 2, message: what.join(' '), name: 'ground_station', file: 'formation/commands',
      line: c.seq,
    });
  }
  return channels;
}

async function main(argv) {
  const args = [...argv];
  const origin = takeOrigin(args);
  if (args.length !== 2) throw new InputError('usage: record-mcap.cjs LIVE.ndjson OUT.mcap [--origin LAT,LON[,ALT]]');
  const [liveFile, out] = args;
  let lines;
  try {
    lines = fs.readFileSync(liveFile, 'utf8').split('\n').filter((l) => l.length);
  } catch (e) {
    throw new InputError(`${liveFile}: ${e.message}`);
  }
  let header = null, end = null;
  const samples = [];
  lines.forEach((line, i) => {
    let j;
    try {
      j = JSON.parse(line);
    } catch (e) {
      throw new InputError(`${liveFile}:${i + 1}: not JSON (${e.message})`);
    }
    if (j.recorder) header = j.recorder;
    else if (j.end) end = j.end;
    else if (typeof j.topic === 'string' && j.sample && typeof j.sample === 'object') samples.push(j);
    else throw new InputError(`${liveFile}:${i + 1}: neither a header, a sample nor the end`);
  });
  if (!header || !Array.isArray(header.uavs) || !(header.dt > 0))
    throw new InputError(`${liveFile}: no recorder header with uavs and dt (not formation_record output?)`);
  if (!end) throw new InputError(`${liveFile}: no end line (the recorder did not finish)`);
  const channels = messagesOf(header, samples, origin);
  const metadata = new Map([['scenario', String(header.scenario)], ['dt_s', String(header.dt)],
                            ['mission', String(header.mission)], ['secure', String(header.secure)],
                            ['recorded', 'live from DDS by formation_record'], ['samples', String(samples.length)],
                            ['frame', 'scenario: x east, y north, z up [m]; log time = simulated time from 0']]);
  const count = await writeMcap(out, channels, metadata, 'uav-formation tools/mcap/record-mcap.cjs');
  process.stdout.write(`record-mcap: ${out}: ${count} messages on ${channels.size} channels from ${samples.length} samples` +
                       `${origin ? '' : ' (no origin: no LocationFix)'}\n`);
}

if (require.main === module)
  main(process.argv.slice(2)).catch((e) => {
    process.stderr.write(`record-mcap: ${e.message}\n`);
    process.exitCode = e instanceof InputError ? 2 : 1;
  });
