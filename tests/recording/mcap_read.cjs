// What both recording checks do first (mcap_check.cjs, live_check.cjs):
// read a run's CSV files, read an MCAP file back with @mcap/core (CRCs
// checked, footer required), and validate every message against its
// channel's JSON schema, each foxglove.* schema being exactly
// @foxglove/schemas' own and any other one of ours by name.
'use strict';
const fs = require('fs');
const path = require('path');
const assert = require('assert');

function csv(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  return lines.slice(1).filter(Boolean).map((l) => Object.fromEntries(l.split(',').map((v, i) => [head[i], v])));
}

// {schemas: id -> record, channels: id -> record, byTopic: topic -> [{t, message}]}
function readMcap(file, modules) {
  const {McapStreamReader} = require(path.join(modules, '@mcap/core'));
  const reader = new McapStreamReader({validateCrcs: true});
  reader.append(fs.readFileSync(file));
  const schemas = new Map(), channels = new Map(), byTopic = new Map();
  let ended = false;
  for (let record; (record = reader.nextRecord());) {
    if (record.type === 'Schema') schemas.set(record.id, record);
    if (record.type === 'Channel') channels.set(record.id, record);
    if (record.type === 'Message') {
      const channel = channels.get(record.channelId);
      assert.ok(channel, `a message on channel ${record.channelId}, never declared`);
      if (!byTopic.has(channel.topic)) byTopic.set(channel.topic, []);
      byTopic.get(channel.topic).push({t: Number(record.logTime) / 1e9, message: JSON.parse(new TextDecoder().decode(record.data))});
    }
    if (record.type === 'Footer') ended = true;
  }
  assert.ok(ended && reader.done(), 'the file ends with its footer');
  return {schemas, channels, byTopic};
}

// Every message valid against its channel's schema; returns how many.
function validateAll({schemas, channels, byTopic}, modules, ours) {
  const foxglove = require(path.join(modules, '@foxglove/schemas', 'jsonschema'));
  const Ajv = require(path.join(modules, 'ajv'));
  const ajv = new Ajv({strict: false, allErrors: true});
  let validated = 0;
  for (const channel of channels.values()) {
    const schema = schemas.get(channel.schemaId);
    assert.strictEqual(schema.encoding, 'jsonschema', `${channel.topic}: schema encoding`);
    assert.strictEqual(channel.messageEncoding, 'json', `${channel.topic}: message encoding`);
    const parsed = JSON.parse(new TextDecoder().decode(schema.data));
    if (schema.name.startsWith('foxglove.'))
      assert.deepStrictEqual(parsed, foxglove[schema.name.slice('foxglove.'.length)],
                             `${channel.topic}: ${schema.name} is @foxglove/schemas' own`);
    else
      assert.ok(ours.includes(schema.name), `${channel.topic}: an unknown schema ${schema.name}`);
    const validate = ajv.compile(parsed);
    for (const {message} of byTopic.get(channel.topic) || []) {
      assert.ok(validate(message), `${channel.topic}: ${ajv.errorsText(validate.errors)}`);
      ++validated;
    }
  }
  return validated;
}

module.exports = {csv, readMcap, validateAll};
