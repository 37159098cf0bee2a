// report.html: draws the run's data (window.FORMATION_REPORT, written by
// formation_report) with the map of map.js and uPlot charts. Nothing is
// fetched: the page works from a file with no network.
'use strict';

(() => {
  const D = window.FORMATION_REPORT;
  const $ = (id) => document.getElementById(id);
  const ids = D.uavs.map((u) => u.id);
  const K = D.t.length;
  const { uavColour, ROLE_NAMES } = FormationMap;
  // One colour per UAV, the same on the map and in every chart.
  const colour = (k) => uavColour(k);
  const SHAPE_GLYPHS = ['●', '▲', '■'];  // the map's marker per role

  // ---- figures and verdict ----
  const R = D.results;
  const fmt = (v, digits = 3) => (v == null ? '–' : typeof v === 'number' ? Number(v.toPrecision(digits)).toString() : String(v));
  $('title').textContent = `${D.scenario}: ${R.policy || ''}${R.mode ? ' (' + R.mode + ')' : ''}`;
  const safety = R.safety || {};
  const verdict = $('verdict');
  verdict.textContent = safety.ok === false ? 'SAFETY VIOLATED: ' + (safety.violations || []).map((v) => v.what).join('; ')
                                            : safety.ok ? 'safety ok' : 'no safety verdict in results.json';
  verdict.className = safety.ok === false ? 'bad' : 'good';
  const figures = [
    ['steps', R.steps], ['simulated time [s]', R.sim_time_s], ['wall time [s]', R.wall_s],
    ['real-time factor', R.real_time_factor], ['P_r (radar detection)', R.p_r && R.p_r.overall],
    ['P_m (missile exposure)', R.p_m && R.p_m.overall], ['energy [J]', R.energy_j],
    ['cost (all the planner weighs)', R.cost && R.cost.total],
    ['cost: tracking / slack / missile exposure',
     R.cost ? [R.cost.tracking, R.cost.slack, R.cost.missile_exposure].map((v) => fmt(v, 4)).join(' / ') : null],
    ['min separation [m]', R.min_separation_m], ['d_min [m]', D.limits.d_min],
    ['terrain clearance min [m]', R.terrain_clearance_min_m], ['connected fraction', R.connected_fraction],
    ['λ2 min', R.lambda2_min], ['link breaks', R.link_breaks], ['collisions', R.collisions],
    ['solver median / p99 [ms]', R.solver ? fmt(R.solver.median_ms) + ' / ' + fmt(R.solver.p99_ms) : null],
    ['solver max_iter hits / failures', R.solver ? R.solver.max_iter_hits + ' / ' + R.solver.failures : null],
  ];
  $('figures').innerHTML = figures.map(([k, v]) => `<tr><th>${k}</th><td>${fmt(v, 4)}</td></tr>`).join('');

  // ---- the map ----
  const canvas = $('map');
  const map = new FormationMap.Map(canvas);
  const allPoints = [];
  D.uavs.forEach((u, c) => D.t.forEach((_, i) => allPoints.push([D.per_uav.x[c][i], D.per_uav.y[c][i]])));
  for (const v of D.threat_versions) for (const th of v.threats) {
    if (th.kind === 'mountain') th.polygon.forEach((p) => allPoints.push(p));
    else allPoints.push([th.x - th.range, th.y - th.range], [th.x + th.range, th.y + th.range]);
  }
  map.fit(allPoints);
  const threatsAt = (t) => {
    let version = D.threat_versions[0];
    for (const v of D.threat_versions) if (v.from == null || v.from <= t + 1e-9) version = v;
    return version.threats.filter((th) => th.appear <= t + 1e-9 && (th.disappear == null || t < th.disappear - 1e-9));
  };
  const at = (c, i) => [D.per_uav.x[c][i], D.per_uav.y[c][i]];
  // ---- the 3D view (scene3d.js): heights exaggerated, said in its legend ----
  const EXAGGERATION = 2;
  let scene = null;
  try {
    const all = [];
    for (const v of D.threat_versions) all.push(...v.threats);
    scene = new FormationScene3D.Scene3D($('scene3d'), {
      uavs: D.uavs.map((u, c) => ({ id: u.id, colour: colour(c) })),
      threats: all,
      tracks: D.uavs.map((u, c) => D.t.map((_, i) => (D.per_uav.x[c][i] == null ? null
        : [D.per_uav.x[c][i], D.per_uav.y[c][i], D.per_uav.z[c][i]]))),
    }, EXAGGERATION);
    $('legend3d').textContent = `Heights ×${EXAGGERATION}. Drag: orbit, wheel: zoom, double click: whole mission. ` +
      'Brown: mountains (the footprint prism the model flies over), red: radar range, maroon: missile range, ' +
      'lines: the tracks flown so far, in each UAV\'s colour.';
  } catch (e) {
    // No WebGL (a browser without a GPU or software renderer): the rest of the page stands.
    scene = null;
    $('scene3d').style.display = 'none';
    $('legend3d').textContent = '3D view unavailable: ' + e.message;
  }
  const slider = $('step');
  slider.max = K - 1;
  let current = K - 1;
  const drawStep = (i) => {
    current = i;
    const t = D.t[i];
    const tracks = [];
    D.uavs.forEach((u, c) => {
      const points = [];
      for (let j = 0; j <= i; ++j) points.push(D.per_uav.x[c][j] == null ? null : at(c, j));
      tracks.push({ colour: colour(c), points });
      const future = [];
      for (let j = i; j < K; ++j) future.push(D.per_uav.x[c][j] == null ? null : at(c, j));
      tracks.push({ colour: colour(c), points: future, faded: true });
    });
    const uavs = [];
    D.uavs.forEach((u, c) => {
      if (D.per_uav.x[c][i] == null) return;
      const r = D.per_uav.role[c][i];
      uavs.push({ id: u.id, role: r < 0 ? u.role : r, alive: r >= 0, colour: colour(c),
                  x: D.per_uav.x[c][i], y: D.per_uav.y[c][i] });
    });
    const index = Object.fromEntries(ids.map((id, c) => [id, c]));
    const links = D.backbone[i].map(([a, b]) => {
      const pa = at(index[a], i), pb = at(index[b], i);
      const d = Math.hypot(pa[0] - pb[0], pa[1] - pb[1]);
      return { a: pa, b: pb, state: d > D.limits.link_limit ? 'stretched' : 'ok' };
    });
    // Each fault marker says what and when: "kill 6 @ 20 s".
    const markers = D.markers.filter((m) => m.t <= t + 1e-9).map((m) => {
      const ids = /(\d+(\s+\d+)*)\s*$/.exec(m.label || '');
      return Object.assign({}, m, { label: `${m.kind}${ids && m.kind !== 'reconfiguration' ? ' ' + ids[1] : ''} @ ${fmt(m.t, 4)} s` });
    });
    map.draw({ threats: threatsAt(t), sectors: D.sectors[i], tracks, uavs, links, markers,
               caption: `t = ${t.toFixed(1)} s   step ${i + 1} of ${K}` });
    if (scene) scene.draw(i, threatsAt(t), D.uavs.map((u, c) => D.per_uav.x[c][i] == null ? null
      : { index: c, x: D.per_uav.x[c][i], y: D.per_uav.y[c][i], z: D.per_uav.z[c][i], alive: D.per_uav.role[c][i] >= 0 })
      .filter(Boolean));
    $('stepLabel').textContent = `t = ${t.toFixed(1)} s`;
    for (const u of charts) u.setCursor({ left: u.valToPos(t, 'x'), top: 10 }, false);
  };
  let playing = null;
  $('play').onclick = () => {
    if (playing) { clearInterval(playing); playing = null; $('play').textContent = 'play'; return; }
    $('play').textContent = 'pause';
    playing = setInterval(() => {
      slider.value = (Number(slider.value) + 1) % K;
      drawStep(Number(slider.value));
    }, 60);
  };
  slider.oninput = () => drawStep(Number(slider.value));
  map.redraw = () => drawStep(current);
  if (scene) scene.redraw = () => drawStep(current);
  const follow = $('follow');
  follow.innerHTML = '<option value="">follow: none</option>' +
    D.uavs.map((u, c) => `<option value="${u.id}" style="color:${colour(c)}">follow UAV ${u.id}</option>`).join('');
  follow.onchange = () => { map.follow = follow.value === '' ? null : Number(follow.value); drawStep(current); };
  $('legend').innerHTML = D.uavs.map((u, c) => `<span style="color:${colour(c)}">${SHAPE_GLYPHS[u.role]} ${u.id}</span>`).join(' ') +
    ' · ' + ROLE_NAMES.map((n, k) => `${SHAPE_GLYPHS[k]} ${n}`).join(', ') +
    ' <span>· wheel: zoom, drag: pan, double click: whole mission · red disc: radar range (dotted: burn-through), ' +
    'dashed maroon: missile range, yellow: jammed sector, brown: mountain footprint, green/orange line: backbone link ' +
    '(orange: beyond R_comm − margin), ×: event</span>';

  // ---- charts ----
  const charts = [];
  const width = Math.min(620, Math.max(360, (document.body.clientWidth - 60) / 2));
  const flat = (v) => D.t.map(() => v);
  const line = (label, stroke, extra = {}) => Object.assign({ label, stroke, width: 1.5, spanGaps: false }, extra);
  const limitLine = (label, stroke = '#d62728') => line(label, stroke, { dash: [6, 4], width: 2 });
  const chart = (el, title, ylabel, series, data, extra = {}) => {
    const opts = Object.assign({
      title, width, height: 260,
      scales: { x: { time: false } },
      series: [{ label: 't [s]' }, ...series],
      axes: [{ label: 't [s]' }, { label: ylabel }],
      legend: { live: true },
      cursor: { sync: { key: 'mission' } },
      hooks: { setCursor: [(u) => { if (u.cursor.event && u.cursor.idx != null && u.data[0] === D.t) {
        slider.value = u.cursor.idx; drawStep(u.cursor.idx); } }] },
    }, extra);
    const u = new uPlot(opts, data, $(el));
    charts.push(u);
    return u;
  };
  const per = (name) => ids.map((_, c) => D.per_uav[name][c]);
  const uavLabel = (c) => `UAV ${ids[c]} (${ROLE_NAMES[D.uavs[c].role]})`;

  chart('altitude', 'Altitude and the terrain below each UAV', 'm',
        [...ids.map((_, c) => line(uavLabel(c), colour(c))),
         ...ids.map((_, c) => line(`terrain under ${ids[c]}`, colour(c), { dash: [3, 3], width: 1 }))],
        [D.t, ...per('z'), ...per('terrain')]);
  chart('separation', 'Minimum separation', 'm',
        [line('closest pair', '#1f77b4'), limitLine('d_min')],
        [D.t, D.min_separation, flat(D.limits.d_min)], { scales: { x: { time: false }, y: { range: (u, lo, hi) => [0, hi * 1.05] } } });
  chart('backbone', 'Longest backbone link', 'm',
        [line('longest backbone link', '#2ca02c'), limitLine('R_comm − link margin', '#ff9900'), limitLine('R_comm')],
        [D.t, D.longest_backbone, flat(D.limits.link_limit), flat(D.limits.comm_range)],
        { scales: { x: { time: false }, y: { range: (u, lo, hi) => [0, hi * 1.05] } } });
  chart('lambda2', 'Algebraic connectivity λ2 (0: disconnected)', 'λ2',
        [line('λ2', '#9467bd'), line('components', '#7f7f7f', { scale: 'c' })],
        [D.t, D.lambda2, D.components],
        { scales: { x: { time: false }, y: { range: (u, lo, hi) => [0, Math.max(1, hi * 1.05)] }, c: { range: [0, Math.max(2, ...D.components.filter((v) => v != null)) + 1] } },
          axes: [{ label: 't [s]' }, { label: 'λ2' }, { side: 1, scale: 'c', label: 'components', grid: { show: false } }] });
  const cumulative = (name) => per(name).map((col) => {
    let sum = 0;
    return col.map((v) => (v == null ? null : (sum += v * D.limits.dt)));
  });
  chart('radar', 'Radar exposure: time seen by a radar, cumulative', 's',
        ids.map((_, c) => line(uavLabel(c), colour(c))), [D.t, ...cumulative('detected')]);
  chart('missile', 'Missile exposure: time inside an unshielded missile range, cumulative', 's',
        ids.map((_, c) => line(uavLabel(c), colour(c))), [D.t, ...cumulative('exposed')]);
  const h = D.solve_ms;
  if (h.counts.length) {
    const centres = h.counts.map((_, k) => Math.sqrt(h.edges[k] * h.edges[k + 1]));
    chart('solver', `Solve times: ${h.solves} solves, median ${fmt(h.median)} ms, p99 ${fmt(h.p99)} ms, max ${fmt(h.max)} ms`,
          'solves', [{ label: 'solves', stroke: '#1f77b4', fill: 'rgba(31,119,180,0.4)', paths: uPlot.paths.bars({ size: [0.9, 40] }) }],
          [centres, h.counts],
          { scales: { x: { time: false, distr: 3 } }, series: [{ label: 'ms' }, { label: 'solves', stroke: '#1f77b4', fill: 'rgba(31,119,180,0.4)', paths: uPlot.paths.bars({ size: [0.9, 40] }) }],
            axes: [{ label: 'solve time [ms] (log)' }, { label: 'solves' }], cursor: {}, hooks: {} });
  }

  // ---- events ----
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
  // events.csv, and the threat map's changes: each threat's window opening
  // and closing, and each new version of the map (threats.json).
  const changes = [];
  const seen = new Set();
  for (const v of D.threat_versions) {
    if (v.from != null) changes.push({ t: v.from, step: Math.round(v.from / D.limits.dt), source: 'threat map',
                                      command: 'new version', outcome: `${v.threats.length} threats` });
    for (const th of v.threats) {
      const open = `${th.id}@${th.appear}`, close = `${th.id}@${th.disappear}`;
      if (th.appear > 0 && !seen.has(open)) {
        seen.add(open);
        changes.push({ t: th.appear, step: Math.round(th.appear / D.limits.dt), source: 'threat map',
                       command: `${th.kind} ${th.id} appears`, outcome: 'active' });
      }
      if (th.disappear != null && !seen.has(close)) {
        seen.add(close);
        changes.push({ t: th.disappear, step: Math.round(th.disappear / D.limits.dt), source: 'threat map',
                       command: `${th.kind} ${th.id} disappears`, outcome: 'inactive' });
      }
    }
  }
  const end = K ? D.t[K - 1] : 0;
  const rows = D.events.concat(changes.filter((e) => e.t <= end + 1e-9)).sort((a, b) => a.t - b.t);
  $('events').innerHTML = rows.length
    ? '<tr><th>t [s]</th><th>step</th><th>source</th><th>command</th><th>outcome</th></tr>' +
      rows.map((e) => `<tr class="${e.outcome.startsWith('refused') ? 'refused' : e.source === 'threat map' ? 'threat' : ''}">` +
                      `<td>${fmt(e.t, 5)}</td><td>${e.step}</td><td>${esc(e.source)}</td><td>${esc(e.command)}</td>` +
                      `<td>${esc(e.outcome)}</td></tr>`).join('')
    : '<tr><td>no events: no operator command, fault, reconfiguration or threat change</td></tr>';

  drawStep(K - 1);
  slider.value = K - 1;
  // For the headless tests: the map (what it drew where) and the charts.
  window.FORMATION_PAGE = { map, scene, charts, drawStep };
  document.body.dataset.ready = 'true';
})();
