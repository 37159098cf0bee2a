#!/usr/bin/env node
// The open-loop study's two markdown tables (deploy/coordination-study.sh):
// fixed rounds (the gap to the joint solve at rounds 1, 2, 3, 5, 10 and 20,
// and the largest pair-row violation), and rounds that stop on a residual
// (the round each step stopped at, the gap there). Reads formation_rounds'
// CSV files and its printed summary (for the joint solve's status and its
// active pair rows).
// Usage: node rounds-table.cjs ROUNDS.csv SETTLING.csv ROUNDS.txt
'use strict';
const fs = require('fs');

function fail(message) {
  process.stderr.write(`rounds-table: ${message}\n`);
  process.exit(2);
}

function readText(file) {
  try {
    return fs.readFileSync(file, 'utf8');
  } catch (e) {
    return fail(`${file}: ${e.message}`);
  }
}

function readCsv(file) {
  const text = readText(file);
  const lines = text.split('\n').filter((l) => l.length > 0);
  if (lines.length === 0) fail(`${file}: empty`);
  const header = lines[0].split(',');
  for (const column of ['scenario', 'step', 'round', 'gap', 'max_violation_m', 'planned'])
    if (!header.includes(column)) fail(`${file}: no column ${column}`);
  return lines.slice(1).map((line, i) => {
    const cells = line.split(',');
    if (cells.length !== header.length) fail(`${file}:${i + 2}: ${cells.length} cells, the header has ${header.length}`);
    const row = {};
    header.forEach((h, k) => (row[h] = h === 'scenario' ? cells[k] : Number(cells[k])));
    return row;
  });
}

// "NAME step S: joint objective V (converged|NOT converged), pair rows A collision (B active) / C link (D active)"
function readSummary(file) {
  const text = readText(file);
  const out = new Map();
  const re = /^(\S+) step (\d+): joint objective \S+ \((converged|NOT converged)\), pair rows \d+ collision \((\d+) active\) \/ \d+ link \((\d+) active\)/;
  for (const line of text.split('\n')) {
    const m = re.exec(line);
    if (m) out.set(`${m[1]}:${m[2]}`, { converged: m[3] === 'converged', collision: m[4], link: m[5] });
  }
  return out;
}

function byCase(rows) {
  const cases = new Map();
  for (const r of rows) {
    const key = `${r.scenario}:${r.step}`;
    if (!cases.has(key)) cases.set(key, []);
    cases.get(key).push(r);
  }
  return cases;
}

const percent = (g) => (Number.isFinite(g) ? `${g >= 0 ? '+' : ''}${(100 * g).toFixed(2)} %` : '—');

function activeCell(summary, key) {
  const s = summary.get(key);
  if (!s) return '?';
  return `${s.collision} / ${s.link}${s.converged ? '' : ' (joint not solved)'}`;
}

function fixedTable(rows, summary) {
  const shown = [1, 2, 3, 5, 10, 20];
  const out = [
    `| case | step | active pair rows (collision / link) | ${shown.map((r) => `round ${r}`).join(' | ')} | largest violation [m] |`,
    `|---|---:|---|${shown.map(() => '---:').join('|')}|---:|`,
  ];
  for (const [key, rs] of byCase(rows)) {
    const converged = summary.get(key)?.converged ?? true;
    const gap = (r) => {
      const row = rs.find((x) => x.round === r);
      return row && converged ? percent(row.gap) : row ? '—' : '';
    };
    const worst = Math.max(...rs.map((x) => x.max_violation_m));
    out.push(`| ${rs[0].scenario} | ${rs[0].step} | ${activeCell(summary, key)} | ${shown.map(gap).join(' | ')} | ${worst.toFixed(1)} |`);
  }
  return out.join('\n');
}

function settlingTable(rows, summary) {
  const out = [
    '| mission | step | active pair rows (collision / link) | UAVs planning, round by round | stopped after round | gap at round 1 | gap where it stopped | largest violation [m] |',
    '|---|---:|---|---|---:|---:|---:|---:|',
  ];
  for (const [key, rs] of byCase(rows)) {
    const converged = summary.get(key)?.converged ?? true;
    const last = rs[rs.length - 1];
    const worst = Math.max(...rs.map((x) => x.max_violation_m));
    const g = (r) => (converged ? percent(r.gap) : '—');
    out.push(`| ${last.scenario} | ${last.step} | ${activeCell(summary, key)} | ${rs.map((x) => x.planned).join(' ')} | ` +
             `${last.round} | ${g(rs[0])} | ${g(last)} | ${worst.toFixed(1)} |`);
  }
  return out.join('\n');
}

if (process.argv.length !== 5) fail('usage: node rounds-table.cjs ROUNDS.csv SETTLING.csv ROUNDS.txt');
// Every input read before anything is written: a bad file leaves no half table.
const summary = readSummary(process.argv[4]);
const fixed = readCsv(process.argv[2]), settling = readCsv(process.argv[3]);
process.stdout.write('Fixed rounds (gap to the joint solve of the same snapshot):\n\n');
process.stdout.write(`${fixedTable(fixed, summary)}\n\n`);
process.stdout.write('Rounds that stop on a residual (at most 10; flown there the same way):\n\n');
process.stdout.write(`${settlingTable(settling, summary)}\n`);
