// What both MCAP recordings share (docs/recording.md): Foxglove's message
// shapes, the scenario frame, one colour per UAV, the threat scene, the
// WGS 84 conversion, the schemas and the writer over @mcap/core.
// tools/mcap/export-mcap.cjs records a finished run from its files,
// tools/mcap/record-mcap.cjs a mission recorded live from DDS.
'use strict';
const fs = require('fs');
const path = require('path');

const root = path.resolve(__dirname, '..', '..');
const modules = process.env.FORMATION_NODE_MODULES || path.join(root, 'build-web', 'node_modules');
const {McapWriter} = require(path.join(modules, '@mcap/core'));
const foxglove = require(path.join(modules, '@foxglove/schemas', 'jsonschema'));

const kFrame = 'scenario';  // the scenario frame: x east, y north, z up [m]

// One colour per UAV, by its place in the scenario: the report's and the
// dashboard's (common/report/web/map.js, UAV_COLOURS).
const kUavColours = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f',
                     '#bcbd22', '#17becf', '#393b79', '#637939', '#8c6d31', '#843c39', '#7b4173', '#3182bd'];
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

// The schemas of the channels the recordings write: Foxglove's own, and
// ours where no Foxglove schema holds the data (formation.*).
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
  if (name === 'formation.Planning') {
    const count = {type: 'integer', minimum: 0};
    return {
      title: name, description: "A UAV's planner at a step, as its report state carried it (idl/formation.idl, PlanningTelemetry)",
      type: 'object',
      properties: {
        t: {type: 'number', description: 'simulated time [s]'},
        step: {type: 'integer'},
        solve_ms: {type: ['number', 'null'], description: 'the last local solve of the step [ms]'},
        rounds: {type: 'integer', description: 'exchange rounds the step took'},
        status: {type: 'integer', description: "the last solve's outcome (solver::Status)"},
        holds: {...count, description: 'rounds that kept the previous plan (cumulative)'},
        guarded: {...count, description: 'rounds with a neighbour guarded for lack of its plan (cumulative)'},
        stale: {...count, description: 'rounds with a neighbour\'s plan or prices missing (cumulative)'},
        split_shortfalls: {...count, description: 'solves that fell short of a collision split row (cumulative)'},
        max_split_shortfall_m: {type: ['number', 'null'], description: 'the largest such shortfall [m]'},
      },
      required: ['t', 'step', 'solve_ms', 'rounds', 'status', 'holds', 'guarded', 'stale', 'split_shortfalls',
                 'max_split_shortfall_m'],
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

// Writes `channels` (topic -> {schema, messages: [{t, message}]}) and one
// metadata record `formation_run` into `file`, beside itself first and then
// renamed into place: a failed write leaves no half file.
async function writeMcap(file, channels, metadata, library) {
  const temp = `${file}.part-${process.pid}`;
  const fd = fs.openSync(temp, 'w');
  const all = [];
  try {
    const writer = new McapWriter({writable: new FileWritable(fd), useStatistics: true, useChunks: true,
                                   useChunkIndex: true, useMessageIndex: true, useSummaryOffsets: true});
    await writer.start({profile: '', library});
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

// Bad arguments or input that is not what the tool reads: exit 2.
class InputError extends Error {}

function parseOrigin(text) {
  const parts = text.split(',').map(Number);
  const [lat, lon, alt = 0] = parts;
  if (parts.length < 2 || parts.length > 3 || !parts.every(Number.isFinite) || Math.abs(lat) > 90 || Math.abs(lon) > 180)
    throw new InputError(`--origin ${text}: expected LAT,LON[,ALT] with LAT in [-90, 90] and LON in [-180, 180]`);
  return {latitude_deg: lat, longitude_deg: lon, altitude_m: alt};
}

// `--origin LAT,LON[,ALT]` taken out of a command line's arguments: the
// origin, or null when not given.
function takeOrigin(args) {
  const o = args.indexOf('--origin');
  if (o < 0) return null;
  if (o + 1 >= args.length) throw new InputError('--origin needs LAT,LON[,ALT]');
  const origin = parseOrigin(args[o + 1]);
  args.splice(o, 2);
  return origin;
}

// A fix of the east-north-up point p (with heading psi) at `origin`.
function locationFix(origin, t, id, p, index) {
  const g = geodetic(origin, p.x, p.y, p.z);
  return {
    timestamp: time(t), frame_id: `uav${id}`, latitude: g.latitude, longitude: g.longitude, altitude: g.altitude,
    position_covariance: [0, 0, 0, 0, 0, 0, 0, 0, 0], position_covariance_type: 0,
    // clockwise from north, in radians
    heading: ((Math.PI / 2 - p.psi) % (2 * Math.PI) + 2 * Math.PI) % (2 * Math.PI), color: uavColour(index),
  };
}

module.exports = {kFrame, colour, uavColour, time, pose, yaw, entity, text, scene, geodetic, threatEntities, versionAt,
                  sectorEntity, schemaOf, writeMcap, InputError, takeOrigin, locationFix};
