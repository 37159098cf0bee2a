// Debian's chromium, headless, driven by playwright-core (npm, installed by
// deploy/install-web-deps.sh into build-web/; it never downloads a browser).
// The flags keep Chromium off the network: this machine has none, and the
// pages under test must need none.
'use strict';
const path = require('path');
const fs = require('fs');

const root = path.resolve(__dirname, '..', '..');
const { chromium } = require(path.join(root, 'build-web', 'node_modules', 'playwright-core'));

const FLAGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
               '--disable-component-update', '--disable-sync'];

async function launch() {
  const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(executablePath)) throw new Error(`${executablePath} not found (deploy/install-deps.sh installs chromium)`);
  return chromium.launch({ executablePath, headless: true, args: FLAGS });
}

// A page that records its errors and every request that left file:// or the
// given origin (there must be none).
async function watchedPage(browser, allowedOrigin) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  // (Chromium logs every HTTP error status as a console error: a 422 for a
  // refused command, or a refused connection once the station has gone, are
  // answers the tests check themselves.)
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) problems.push('console error: ' + m.text());
  });
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.startsWith('file://') || (allowedOrigin && url.startsWith(allowedOrigin))) return route.continue();
    problems.push('network request: ' + url);
    return route.abort();
  });
  return { context, page, problems };
}

function check(condition, message) {
  if (!condition) throw new Error(message);
  console.log('ok: ' + message);
}

module.exports = { launch, watchedPage, check, root };
