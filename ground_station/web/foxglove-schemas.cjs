// Writes the JSON schemas of @foxglove/schemas the Foxglove bridge
// advertises (ground_station/foxglove_bridge.h) as one JSON object, by
// schema name, for the build to compile in: the station serves Foxglove's
// own schemas, never a copy kept in this tree.
//   node foxglove-schemas.cjs NODE_MODULES OUT.json
'use strict';
const fs = require('fs');
const path = require('path');
const [modules, out] = process.argv.slice(2);
const schemas = require(path.join(modules, '@foxglove', 'schemas', 'jsonschema'));
const names = ['PoseInFrame', 'LocationFix', 'SceneUpdate', 'Log'];
const picked = {};
for (const n of names) {
  if (!schemas[n]) throw new Error(`@foxglove/schemas has no ${n}`);
  picked[`foxglove.${n}`] = schemas[n];
}
fs.writeFileSync(`${out}.tmp`, JSON.stringify(picked));
fs.renameSync(`${out}.tmp`, out);
