#!/usr/bin/env node
// The ROS 2 message package from idl/formation.idl: one .msg per struct of
// module formation::msg, field for field, so that a sample's CDR is the same
// bytes under either definition (docs/ros2.md).
//
//   node idl/ros2/idl-to-msg.cjs IDL MSGDIR          write MSGDIR/<Type>.msg
//   node idl/ros2/idl-to-msg.cjs --check IDL MSGDIR  exit 1 naming every .msg
//                                                    that is not what IDL gives
//
// It reads the subset of IDL the file uses (structs of primitives, bounded
// strings and sequences, nested structs, @key, // comments) and refuses
// anything else by line, rather than guessing a mapping.
'use strict';
const fs = require('fs');
const path = require('path');

// IDL primitive -> ROS 2 .msg primitive (the rosidl type mapping: the CDR
// of each pair is the same size and alignment).
const kPrimitive = {
  'boolean': 'bool',
  'octet': 'byte',
  'short': 'int16',
  'unsigned short': 'uint16',
  'long': 'int32',
  'unsigned long': 'uint32',
  'long long': 'int64',
  'unsigned long long': 'uint64',
  'float': 'float32',
  'double': 'float64',
};

// ROS 2's rules for names (rosidl_adapter): fields snake_case, types CamelCase.
const kFieldName = /^(?!.*__)(?!.*_$)[a-z][a-z0-9_]*$/;
const kTypeName = /^[A-Z][A-Za-z0-9]*$/;

function fail(where, what) {
  const e = new Error(`${where}: ${what}`);
  e.refusal = true;
  throw e;
}

// The element type as .msg spells it, or a refusal.
function msgType(idlType, structs, where) {
  const t = idlType.trim().replace(/\s+/g, ' ');
  if (kPrimitive[t]) return kPrimitive[t];
  let m = /^string(?:<\s*(\d+)\s*>)?$/.exec(t);
  if (m) return m[1] ? `string<=${m[1]}` : 'string';
  if (structs.has(t)) return t;
  fail(where, `type '${t}' has no ROS 2 mapping here (declare structs before use)`);
}

function fieldType(idlType, structs, where) {
  const m = /^sequence<\s*(.+?)\s*(?:,\s*(\d+)\s*)?>$/.exec(idlType.trim());
  if (!m) return msgType(idlType, structs, where);
  if (/^sequence</.test(m[1])) fail(where, 'a sequence of sequences has no .msg form');
  return `${msgType(m[1], structs, where)}[${m[2] ? '<=' + m[2] : ''}]`;
}

// The structs of `text` in order: {name, comments[], fields[{type, name, key, above[], comment}]}.
function parseIdl(text, file) {
  const structs = new Map();
  const modules = [];
  let current = null;
  let pending = [];  // comment lines just above a struct or field
  text.split('\n').forEach((raw, i) => {
    const where = `${file}:${i + 1}`;
    const slash = raw.indexOf('//');
    const code = (slash >= 0 ? raw.slice(0, slash) : raw).trim();
    const comment = slash >= 0 ? raw.slice(slash + 2).trim() : '';
    if (raw.includes('/*')) fail(where, 'block comments are not read; use //');
    if (!code) {
      if (comment) pending.push(comment);
      else if (!current) pending = [];
      return;
    }
    let m;
    if ((m = /^module\s+(\w+)\s*\{$/.exec(code)) && !current) {
      modules.push(m[1]);
      pending = [];
    } else if (code === '};' && !current) {
      modules.pop();
    } else if ((m = /^struct\s+(\w+)\s*\{$/.exec(code)) && !current) {
      if (modules.join('::') !== 'formation::msg') fail(where, `struct ${m[1]} is not in module formation::msg`);
      if (!kTypeName.test(m[1])) fail(where, `struct ${m[1]}: ROS 2 type names are CamelCase`);
      current = {name: m[1], comments: pending, fields: []};
      pending = [];
    } else if (code === '};' && current) {
      if (!current.fields.length) fail(where, `struct ${current.name} has no field (a .msg needs one)`);
      structs.set(current.name, current);
      current = null;
      pending = [];
    } else if (current && (m = /^(@key\s+)?(.+?)\s+(\w+)\s*;$/.exec(code))) {
      if (!kFieldName.test(m[3])) fail(where, `field ${m[3]}: ROS 2 field names are snake_case`);
      current.fields.push({
        type: fieldType(m[2], structs, where),
        name: m[3],
        key: Boolean(m[1]),
        above: pending,
        comment,
      });
      pending = [];
    } else {
      fail(where, `not understood: '${code}'`);
    }
  });
  if (current) fail(file, `struct ${current.name} is not closed`);
  if (modules.length) fail(file, `module ${modules.join('::')} is not closed`);
  if (!structs.size) fail(file, 'no struct in module formation::msg');
  return [...structs.values()];
}

function msgText(struct, idlName) {
  const lines = [`# Generated from ${idlName} (struct formation::msg::${struct.name}) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.`];
  for (const c of struct.comments) lines.push(`# ${c}`);
  for (const f of struct.fields) {
    for (const c of f.above) lines.push(`# ${c}`);
    const notes = [f.key ? 'the DDS key' : '', f.comment].filter(Boolean).join('; ');
    lines.push(`${f.type} ${f.name}${notes ? '  # ' + notes : ''}`);
  }
  return lines.join('\n') + '\n';
}

function main(argv) {
  const check = argv[0] === '--check';
  const [idl, dir] = check ? argv.slice(1) : argv;
  if (!idl || !dir) {
    process.stderr.write('usage: idl-to-msg.cjs [--check] IDL MSGDIR\n');
    return 2;
  }
  let structs;
  try {
    structs = parseIdl(fs.readFileSync(idl, 'utf8'), idl);
  } catch (e) {
    process.stderr.write(`idl-to-msg: ${e.refusal ? e.message : `${idl}: ${e.message}`}\n`);
    return 2;
  }
  const idlName = `idl/${path.basename(idl)}`;
  const wanted = new Map(structs.map((s) => [`${s.name}.msg`, msgText(s, idlName)]));
  if (!check) {
    fs.mkdirSync(dir, {recursive: true});
    for (const [name, text] of wanted) fs.writeFileSync(path.join(dir, name), text);
    return 0;
  }
  const stale = [];
  for (const [name, text] of wanted) {
    const file = path.join(dir, name);
    if (!fs.existsSync(file)) stale.push(`${file}: missing`);
    else if (fs.readFileSync(file, 'utf8') !== text) stale.push(`${file}: not what ${idl} gives`);
  }
  const present = fs.existsSync(dir) ? fs.readdirSync(dir).filter((f) => f.endsWith('.msg')) : [];
  for (const f of present) if (!wanted.has(f)) stale.push(`${path.join(dir, f)}: no struct of ${idl} is ${f.slice(0, -4)}`);
  for (const s of stale) process.stderr.write(`idl-to-msg --check: ${s}\n`);
  if (stale.length) process.stderr.write(`idl-to-msg --check: regenerate with: node idl/ros2/idl-to-msg.cjs ${idl} ${dir}\n`);
  return stale.length ? 1 : 0;
}

if (require.main === module) process.exitCode = main(process.argv.slice(2));
module.exports = {parseIdl, msgText};
