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
const path = require('path');

const root = path.resolve(__dirname, '..', '..');
const modules = process.env.FORMATION_NODE_MODULES || path.join(root, 'build-web', 'node_modules');
const {McapWriter} = require(path.join(modules, '@mcap/core'));
const foxglove = require(path.join(modules, '@foxglove/schemas', 'jsonschema'));

const kFrame = 'scenario';  // the scenario frame: x east, y north, z up [m]

// One colour per UAV (d3's category10, in the scenario's order of UAVs).
const kUavColours = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22',
                     '#17becf'];
function colour(hex, a = 1) {
  const n = parseInt(hex.slice(1), 16);
  return {r: ((n >> 16) & 255) / 255, g: ((n >> 8) & 255) / 255, b: (n & 255) / 255, a};
}
const uavColour = (index, a = 1) => colour(kUavColours[index % kUavColours.length], a);

function time(t) {
  const ns = BigInt(Math.round(t * 1e9));
  return {sec: Number(ns / 1000000000n), nsec: Number(ns % 1000000000n)};
}
const identity = {x: 0, y: 0, z: 0, w: 1};
const pose = (x, y, z, orientation = identity) => ({position: {x, y, z}, orientation});
// A heading ψ (counter-clockwise from east, docs/model.md) as a rotation about z.
const yaw = (psi) => ({x: 0, y: 0, z: Math.sin(psi / 2), w: Math.cos(psi / 2)});

function entity(t, id, parts, lifetime = 0) {
  return {
    timestamp: time(t), frame_id: kFrame, id, lifetime: time(lifetime), frame_locked: false, metadata: [],
    arrows: [], cubes: [], spheres: [], cylinders: [], lines: [], triangles: [], texts: [], models: [], ...parts,
  };
}
const text = (x, y, z, label, c) =>
    ({pose: pose(x, y, z), billboard: true, font_size: 14, scale_invariant: true, color: c, text: label});
// A scene that replaces the topic's previous one whole.
const scene = (t, entities) => ({deletions: [{timestamp: time(t), type: 1, id: ''}], entities});

// WGS 84: a point of the east-north-up plane at `origin` as latitude,
// longitude [deg] and height above the ellipsoid [m] (through ECEF).
function geodetic(origin, e, n, u) {
  const a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const lat0 = origin.latitude_deg * Math.PI / 180, lon0 = origin.longitude_deg * Math.PI / 180;
  const N0 = a / Math.sqrt(1 - e2 * Math.sin(lat0) ** 2);
  const h0 = origin.altitude_m;
  const x0 = (N0 + h0) * Math.cos(lat0) * Math.cos(lon0);
  const y0 = (N0 + h0) * Math.cos(lat0) * Math.sin(lon0);
  const z0 = (N0 * (1 - e2) + h0) * Math.sin(lat0);
  const [sl, cl, so, co] = [Math.sin(lat0), Math.cos(lat0), Math.sin(lon0), Math.cos(lon0)];
  const x = x0 - so * e - sl * co * n + cl * co * u;
  const y = y0 + co * e - sl * so * n + cl * so * u;
  const z = z0 + cl * n + sl * u;
  // Bowring's iteration, converged to well under a millimetre in 4 steps.
  const lon = Math.atan2(y, x), p = Math.hypot(x, y);
  let lat = Math.atan2(z, p * (1 - e2)), h = 0;
  for (let i = 0; i < 6; ++i) {
    const N = a / Math.sqrt(1 - e2 * Math.sin(lat) ** 2);
    h = p / Math.cos(lat) - N;
    lat = Math.atan2(z, p * (1 - e2 * N / (N + h)));
  }
  return {latitude: lat * 180 / Math.PI, longitude: lon * 180 / Math.PI, altitude: h};
}

// The threats active at time t of a map version, as scene entities: radar
// and missile domes (their range; a radar's burn-through range inside),
// mountains as their prism (footprint polygon up to the height).
function threatEntities(t, threats) {
  const out = [];
  for (const th of threats) {
    if (t < th.appear || (th.disappear !== null && t >= th.disappear)) continue;
    const z = th.z || 0;
    if (th.kind === 'mountain') {
      const points = [];
      const ring = th.polygon;
      for (let k = 0; k < ring.length; ++k) {
        const [ax, ay] = ring[k], [bx, by] = ring[(k + 1) % ring.length];
        points.push({x: th.x, y: th.y, z: th.height}, {x: ax, y: ay, z: th.height}, {x: bx, y: by, z: th.height});
        points.push({x: ax, y: ay, z: 0}, {x: bx, y: by, z: 0}, {x: bx, y: by, z: th.height});
        points.push({x: ax, y: ay, z: 0}, {x: bx, y: by, z: th.height}, {x: ax, y: ay, z: th.height});
      }
      out.push(entity(t, th.id, {
        triangles: [{pose: pose(0, 0, 0), points, color: colour('#8c6d46', 0.85), colors: [], indices: []}],
        texts: [text(th.x, th.y, th.height + 50, th.id, colour('#5a4630'))],
      }));
    } else {
      const spheres = [{pose: pose(th.x, th.y, z), size: {x: 2 * th.range, y: 2 * th.range, z: 2 * th.range},
                        color: th.kind === 'radar' ? colour('#d62728', 0.10) : colour('#800000', 0.10)}];
      if (th.kind === 'radar' && th.jammed_range > 0)
        spheres.push({pose: pose(th.x, th.y, z), size: {x: 2 * th.jammed_range, y: 2 * th.jammed_range,
                      z: 2 * th.jammed_range}, color: colour('#d62728', 0.18)});
      out.push(entity(t, th.id, {spheres, texts: [text(th.x, th.y, z + 100, th.id, colour('#800000'))]}));
    }
  }
  return out;
}

// The version of the threat map in force at t (versions start at null = 0).
function versionAt(versions, t) {
  let current = versions[0];
  for (const v of versions) if (v.from === null || v.from <= t + 1e-9) current = v;
  return current;
}

// A jammed sector [jammer, threat, x, y, bearing, half angle, inner, outer]
// as a flat annular sector at the site's height (the report's drawing).
function sectorEntity(t, s, index) {
  const [jammer, threat, x, y, bearing, half, inner, outer] = s;
  const n = 8;  // arc segments
  const points = [], indices = [];
  const cm = (v) => Math.round(v * 100) / 100;
  for (let k = 0; k <= n; ++k) {
    const a = bearing - half + (2 * half * k) / n;
    points.push({x: cm(x + inner * Math.cos(a)), y: cm(y + inner * Math.sin(a)), z: 5},
                {x: cm(x + outer * Math.cos(a)), y: cm(y + outer * Math.sin(a)), z: 5});
  }
  for (let k = 0; k < n; ++k) indices.push(2 * k, 2 * k + 1, 2 * k + 3, 2 * k, 2 * k + 3, 2 * k + 2);
  return entity(t, `jam-${jammer}-${threat}-${index}`,
                {triangles: [{pose: pose(0, 0, 0), points, color: colour('#ffc800', 0.3), colors: [], indices}]});
}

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
      if (origin) {
        const g = geodetic(origin, p.x, p.y, p.z);
        add(`/uav${u.id}/location`, 'foxglove.LocationFix', t, {
          timestamp: time(t), frame_id: `uav${u.id}`, latitude: g.latitude, longitude: g.longitude, altitude: g.altitude,
          position_covariance: [0, 0, 0, 0, 0, 0, 0, 0, 0], position_covariance_type: 0,
          // clockwise from north, in radians
          heading: ((Math.PI / 2 - p.psi) % (2 * Math.PI) + 2 * Math.PI) % (2 * Math.PI), color: uavColour(k),
        });
      }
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

// The schemas of the channels this file writes: Foxglove's own, and one of
// ours (the connectivity figures, which no Foxglove schema holds).
function schemaOf(name) {
  if (name.startsWith('foxglove.')) {
    const schema = foxglove[name.slice('foxglove.'.length)];
    if (!schema || schema.title !== name) throw new Error(`no schema ${name} in @foxglove/schemas`);
    return schema;
  }
  if (name === 'formation.Connectivity') {
    const number = {type: ['number', 'null']};
    return {
      title: name, description: "The formation's connectivity at a step (connectivity.csv and the step's geometry)",
      type: 'object',
      properties: {
        t: {type: 'number', description: 'simulated time [s]'},
        edges: {type: ['integer', 'null'], description: 'links in range'},
        components: {type: ['integer', 'null'], description: 'connected components of the communication graph'},
        lambda2: {...number, description: 'algebraic connectivity of the graph'},
        min_separation_m: {...number, description: 'smallest distance between two alive UAVs [m]'},
        longest_backbone_m: {...number, description: 'longest link of the backbone (minimum spanning tree) [m]'},
      },
      required: ['t', 'edges', 'components', 'lambda2', 'min_separation_m', 'longest_backbone_m'],
    };
  }
  throw new Error(`unknown schema ${name}`);
}

// @mcap/core's IWritable over a file descriptor.
class FileWritable {
  constructor(fd) { this.fd = fd; this.offset = 0n; }
  position() { return this.offset; }
  async write(buffer) {
    let done = 0;
    while (done < buffer.length) done += fs.writeSync(this.fd, buffer, done, buffer.length - done);
    this.offset += BigInt(buffer.length);
  }
}

async function writeMcap(file, data, channels) {
  const temp = `${file}.part-${process.pid}`;
  const fd = fs.openSync(temp, 'w');
  const all = [];
  try {
    const writer = new McapWriter({writable: new FileWritable(fd), useStatistics: true, useChunks: true,
                                   useChunkIndex: true, useMessageIndex: true, useSummaryOffsets: true});
    await writer.start({profile: '', library: 'uav-formation tools/mcap/export-mcap.cjs'});
    const schemaIds = new Map();
    for (const [topic, {schema, messages}] of channels) {
      if (!schemaIds.has(schema))
        schemaIds.set(schema, await writer.registerSchema({name: schema, encoding: 'jsonschema',
          data: new TextEncoder().encode(JSON.stringify(schemaOf(schema)))}));
      const channelId = await writer.registerChannel({topic, schemaId: schemaIds.get(schema), messageEncoding: 'json',
                                                      metadata: new Map()});
      messages.forEach((m, sequence) => all.push({channelId, sequence, ...m}));
    }
    all.sort((a, b) => a.t - b.t || a.channelId - b.channelId || a.sequence - b.sequence);
    for (const m of all) {
      const ns = BigInt(Math.round(m.t * 1e9));
      await writer.addMessage({channelId: m.channelId, sequence: m.sequence, logTime: ns, publishTime: ns,
                               data: new TextEncoder().encode(JSON.stringify(m.message))});
    }
    const metadata = new Map([['scenario', String(data.scenario)], ['dt_s', String(data.limits.dt)],
                              ['frame', 'scenario: x east, y north, z up [m]; log time = simulated time from 0']]);
    if (data.results && typeof data.results === 'object')
      for (const key of ['verdict', 'steps', 'min_separation_m', 'collisions', 'objective'])
        if (key in data.results) metadata.set(key, JSON.stringify(data.results[key]));
    await writer.addMetadata({name: 'formation_run', metadata});
    await writer.end();
    fs.closeSync(fd);
    fs.renameSync(temp, file);
  } catch (e) {
    try { fs.closeSync(fd); } catch (_) { /* already closed */ }
    fs.rmSync(temp, {force: true});
    throw e;
  }
  return all.length;
}

// Bad arguments or a file that is not report data: exit 2.
class InputError extends Error {}

function parseOrigin(text) {
  const parts = text.split(',').map(Number);
  const [lat, lon, alt = 0] = parts;
  if (parts.length < 2 || parts.length > 3 || !parts.every(Number.isFinite) || Math.abs(lat) > 90 || Math.abs(lon) > 180)
    throw new InputError(`--origin ${text}: expected LAT,LON[,ALT] with LAT in [-90, 90] and LON in [-180, 180]`);
  return {latitude_deg: lat, longitude_deg: lon, altitude_m: alt};
}

async function main(argv) {
  const args = [...argv];
  let origin = null;
  const o = args.indexOf('--origin');
  if (o >= 0) {
    if (o + 1 >= args.length) throw new InputError('--origin needs LAT,LON[,ALT]');
    origin = parseOrigin(args[o + 1]);
    args.splice(o, 2);
  }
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
  const count = await writeMcap(out, data, channels);
  process.stdout.write(`export-mcap: ${out}: ${count} messages on ${channels.size} channels` +
                       `${origin ? '' : ' (no origin: no LocationFix)'}\n`);
}

if (require.main === module)
  main(process.argv.slice(2)).catch((e) => {
    process.stderr.write(`export-mcap: ${e.message}\n`);
    process.exitCode = e instanceof InputError ? 2 : 1;
  });
module.exports = {geodetic};
