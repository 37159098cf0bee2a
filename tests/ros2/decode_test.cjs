// Decodes the CDR payloads tests/ros2/wire_capture took off the wire of a
// --ros2-names mission with @foxglove/rosmsg2-serialization, from the
// ROS 2 .msg definitions alone (idl/ros2/formation_msgs/msg), and checks
// every field against what Fast DDS's generated code read from the same
// bytes (<Type>.json).
//
//   node decode_test.cjs SOURCE_DIR CAPTURE_DIR
'use strict';
const fs = require('fs');
const path = require('path');
const assert = require('assert');

const [source, captureDir] = process.argv.slice(2);
if (!source || !captureDir) {
  process.stderr.write('usage: decode_test.cjs SOURCE_DIR CAPTURE_DIR\n');
  process.exit(2);
}
const msgDir = path.resolve(source, 'idl', 'ros2', 'formation_msgs', 'msg');
// deploy/install-web-deps.sh installs the npm packages there.
const modules = path.resolve(source, 'build-web', 'node_modules');
const {parse} = require(path.join(modules, '@foxglove/rosmsg'));
const {MessageReader} = require(path.join(modules, '@foxglove/rosmsg2-serialization'));

const kPackage = 'formation_msgs';
const msgText = (type) => fs.readFileSync(path.join(msgDir, `${type}.msg`), 'utf8');

// The definition as ROS 2 tools hand it over (rosbag2, Foxglove): the
// type's .msg, then each type it uses, after a separator line.
function fullDefinition(type) {
  const parts = [msgText(type)];
  const seen = new Set([type]);
  const queue = [type];
  while (queue.length) {
    const t = queue.shift();
    for (const line of msgText(t).split('\n')) {
      const m = /^([A-Z][A-Za-z0-9]*)(\[[^\]]*\])?\s/.exec(line);
      if (m && !seen.has(m[1])) {
        seen.add(m[1]);
        queue.push(m[1]);
        parts.push(`${'='.repeat(80)}\nMSG: ${kPackage}/${m[1]}\n${msgText(m[1])}`);
      }
    }
  }
  return parts.join('\n');
}

// Expected (the JSON of the generated code) against decoded (rosmsg2): 64-bit
// integers arrive as BigInt and were written as decimal strings; NaN was
// written as null; byte (octet) fields arrive as numbers.
function compare(expected, decoded, where) {
  if (expected === null) {
    assert.ok(typeof decoded === 'number' && Number.isNaN(decoded), `${where}: expected NaN, decoded ${decoded}`);
  } else if (Array.isArray(expected)) {
    const items = Array.from(decoded);
    assert.strictEqual(items.length, expected.length, `${where}: length`);
    expected.forEach((e, i) => compare(e, items[i], `${where}[${i}]`));
  } else if (typeof expected === 'object') {
    assert.ok(decoded && typeof decoded === 'object', `${where}: expected a struct, decoded ${decoded}`);
    const fields = Object.keys(expected);
    assert.deepStrictEqual(Object.keys(decoded).sort(), [...fields].sort(), `${where}: the fields`);
    for (const f of fields) compare(expected[f], decoded[f], where ? `${where}.${f}` : f);
  } else if (typeof decoded === 'bigint') {
    assert.strictEqual(decoded.toString(), String(expected), `${where}`);
  } else {
    assert.strictEqual(decoded, expected, `${where}`);
  }
}

const types = fs.readdirSync(captureDir).filter((f) => f.endsWith('.cdr')).map((f) => f.slice(0, -4)).sort();
const wanted = ['Command', 'ConnectivityReport', 'RoundData', 'Threat', 'UavState'];
assert.deepStrictEqual(types, wanted, 'a capture of every top-level type');
let fields = 0;
const count = (v) => (Array.isArray(v) ? v.reduce((n, x) => n + count(x), 0)
                      : v && typeof v === 'object' ? Object.values(v).reduce((n, x) => n + count(x), 0) : 1);
for (const type of types) {
  const reader = new MessageReader(parse(fullDefinition(type), {ros2: true}));
  const bytes = fs.readFileSync(path.join(captureDir, `${type}.cdr`));
  const {topic, fields: expected} = JSON.parse(fs.readFileSync(path.join(captureDir, `${type}.json`), 'utf8'));
  const decoded = reader.readMessage(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
  compare(expected, decoded, '');
  fields += count(expected);
  console.log(`decode_test: ${kPackage}/msg/${type} from ${topic}: ${bytes.length} bytes, ${count(expected)} values equal`);
}
console.log(`decode_test: ${types.length} types, ${fields} values decoded from the .msg definitions as the IDL's code read them`);
