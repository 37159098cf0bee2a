// A client of the ground station's Foxglove bridge, built on
// @foxglove/ws-protocol (over the ws package): it connects during a
// real-time mission, subscribes to every channel, and checks that every
// UAV's pose arrives, each message valid against the JSON schema its
// channel advertises (which must be @foxglove/schemas' own). Before that,
// connections the bridge must refuse: no token, a wrong one, another web
// page's Origin, a Host that is not the bridge's.
//
//   node ws_client_test.cjs SOURCE_DIR URL UAVS
// URL is the bridge's address with its token, as the station logs it.
'use strict';
const path = require('path');
const assert = require('assert');

const [source, url, uavsText] = process.argv.slice(2);
if (!source || !url || !uavsText) {
  process.stderr.write('usage: ws_client_test.cjs SOURCE_DIR URL UAVS\n');
  process.exit(2);
}
const modules = path.resolve(source, 'build-web', 'node_modules');
const WebSocket = require(path.join(modules, 'ws'));
const {FoxgloveClient} = require(path.join(modules, '@foxglove/ws-protocol'));
const foxglove = require(path.join(modules, '@foxglove/schemas', 'jsonschema'));
const Ajv = require(path.join(modules, 'ajv'));
const uavs = Number(uavsText);
const wanted = 3;  // poses per UAV

// The HTTP status a handshake is answered with (101: it opened).
function handshake(address, headers = {}) {
  return new Promise((resolve) => {
    const ws = new WebSocket(address, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], {headers});
    ws.on('open', () => { ws.close(); resolve(101); });
    ws.on('unexpected-response', (_req, res) => resolve(res.statusCode));
    ws.on('error', () => resolve(-1));
  });
}

async function refusals() {
  const bare = url.replace(/\?token=.*/, '');
  const port = new URL(url).port;
  const cases = [
    ['no token', bare, {}, 401],
    ['a wrong token', `${bare}?token=0123456789abcdef0123456789abcdef`, {}, 401],
    ['another web page', url, {Origin: 'https://attacker.example'}, 403],
    ['a rebound host name', url, {Host: `attacker.example:${port}`}, 403],
  ];
  for (const [what, address, headers, status] of cases) {
    const got = await handshake(address, headers);
    assert.strictEqual(got, status, `${what}: answered ${got}, expected ${status}`);
    console.log(`ws_client_test: ${what} refused (${got})`);
  }
}

function subscribeAndCount() {
  return new Promise((resolve, reject) => {
    const client = new FoxgloveClient({ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL])});
    const ajv = new Ajv({strict: false, allErrors: true});
    const channels = new Map();  // subscription id -> {topic, validate}
    const poses = new Map();
    let messages = 0, server = '';
    const timer = setTimeout(() => {
      client.close();
      reject(new Error(`in 60 s: poses per UAV ${JSON.stringify([...poses])}, ${messages} messages`));
    }, 60000);
    client.on('serverInfo', (info) => { server = info.name; });
    client.on('error', (e) => { clearTimeout(timer); reject(e); });
    client.on('advertise', (list) => {
      for (const c of list) {
        try {
          assert.strictEqual(c.encoding, 'json', `${c.topic}: encoding`);
          assert.strictEqual(c.schemaEncoding, 'jsonschema', `${c.topic}: schema encoding`);
          const schema = JSON.parse(c.schema);
          assert.deepStrictEqual(schema, foxglove[c.schemaName.replace('foxglove.', '')],
                                 `${c.topic}: ${c.schemaName} is @foxglove/schemas' own`);
          channels.set(client.subscribe(c.id), {topic: c.topic, validate: ajv.compile(schema)});
        } catch (e) {
          clearTimeout(timer);
          reject(e);
        }
      }
    });
    client.on('message', ({subscriptionId, data}) => {
      const channel = channels.get(subscriptionId);
      const message = JSON.parse(new TextDecoder().decode(data));
      if (!channel.validate(message)) {
        clearTimeout(timer);
        reject(new Error(`${channel.topic}: ${ajv.errorsText(channel.validate.errors)}`));
        return;
      }
      ++messages;
      const m = /^\/uav(\d+)\/pose$/.exec(channel.topic);
      if (m) poses.set(Number(m[1]), (poses.get(Number(m[1])) || 0) + 1);
      if (poses.size === uavs && [...poses.values()].every((n) => n >= wanted)) {
        clearTimeout(timer);
        client.close();
        resolve({server, messages, topics: [...new Set([...channels.values()].map((c) => c.topic))], poses});
      }
    });
  });
}

(async () => {
  await refusals();
  const got = await subscribeAndCount();
  console.log(`ws_client_test: ${got.server}: ${got.topics.length} channels (${got.topics.join(', ')}); ` +
              `${got.messages} messages valid against their schemas; poses per UAV ` +
              `${[...got.poses].map(([id, n]) => `${id}:${n}`).join(' ')}`);
})().catch((e) => {
  process.stderr.write(`ws_client_test: ${e.message}\n`);
  process.exitCode = 1;
});
