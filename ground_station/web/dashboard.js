// The ground station's live page: polls /api/state (the station publishes
// one state per step) and draws it with map.js; the command box posts one
// operator line to /api/command, which the station parses exactly as a
// line on stdin. A token given in the page's address (?token=) is sent
// with every request.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const token = new URLSearchParams(location.search).get('token');
  const headers = token ? { Authorization: 'Bearer ' + token } : {};
  const map = new FormationMap.Map($('map'));
  const tracks = {};  // id -> [[x, y], ...], the last few hundred steps
  let scenario = null, lastStep = -1, lastChange = Date.now();
  const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]));
  const { uavColour, ROLE_NAMES, LINK_COLOURS } = FormationMap;
  const SHAPE_GLYPHS = ['●', '▲', '■'];
  let colourOf = () => '#444';  // UAV id -> its colour, once the scenario is known
  let lastState = null;
  map.redraw = () => { if (lastState) show(lastState); };
  $('legend').innerHTML = ROLE_NAMES.map((n, k) => `<span>${SHAPE_GLYPHS[k]} ${n}</span>`).join(' ') +
    ' (one colour per UAV; wheel: zoom, drag: pan, double click: whole mission) links: ' + Object.entries(LINK_COLOURS).filter(([k]) => k !== 'broken').map(([k, c]) => `<span style="color:${c}">— ${k}</span>`).join(' ') +
    ' · red disc: radar range, dashed: missile range, brown: mountain';

  async function loadScenario() {
    const r = await fetch('api/scenario', { headers });
    if (!r.ok) throw new Error('api/scenario: HTTP ' + r.status);
    scenario = await r.json();
    $('title').textContent = `${scenario.name}: mission ${scenario.mission} on DDS domain ${scenario.domain} (${scenario.mode})`;
    map.fit(scenario.bounds);
    const index = Object.fromEntries(scenario.uavs.map((u, k) => [u.id, k]));
    colourOf = (id) => uavColour(index[id] ?? 0);
  }

  function show(state) {
    lastState = state;
    if (state.step == null || state.step < 0) {
      $('status').textContent = 'waiting for the agents…';
      return;
    }
    if (state.step !== lastStep) {
      lastStep = state.step;
      lastChange = Date.now();
      for (const u of state.uavs) {
        const tr = (tracks[u.id] = tracks[u.id] || []);
        tr.push([u.x, u.y]);
        if (tr.length > 400) tr.shift();
      }
    }
    const st = $('status');
    st.dataset.step = state.step;
    st.dataset.finished = state.finished ? 'true' : 'false';
    st.className = state.finished ? 'finished' : '';
    st.textContent = `step ${state.step + 1} of ${state.steps} · t = ${state.t.toFixed(1)} s · ` +
      `real-time factor ${state.real_time_factor.toFixed(2)}× · UAVs alive ${state.alive} of ${state.uavs_total}` +
      (state.finished ? ' · mission over' : '');
    const byId = Object.fromEntries(state.uavs.map((u) => [u.id, u]));
    const links = state.links.filter((l) => byId[l.a] && byId[l.b])
      .map((l) => ({ a: [byId[l.a].x, byId[l.a].y], b: [byId[l.b].x, byId[l.b].y], state: l.state }));
    map.draw({
      threats: state.threats, sectors: state.sectors || [], links,
      tracks: state.uavs.map((u) => ({ colour: colourOf(u.id), points: tracks[u.id] || [] })),
      uavs: state.uavs.map((u) => Object.assign({ colour: colourOf(u.id) }, u)), markers: [],
      caption: `t = ${state.t.toFixed(1)} s`,
    });
    $('events').innerHTML = '<tr><th>t [s]</th><th>source</th><th>command</th><th>outcome</th></tr>' +
      state.events.slice().reverse().map((e) => `<tr class="${e.outcome.startsWith('refused') ? 'refused' : ''}">` +
        `<td>${e.t.toFixed(1)}</td><td>${esc(e.source)}</td><td>${esc(e.command)}</td><td>${esc(e.outcome)}</td></tr>`).join('');
  }

  async function poll() {
    try {
      const r = await fetch('api/state', { headers, cache: 'no-store' });
      if (r.ok) show(await r.json());
      else $('status').textContent = 'api/state: HTTP ' + r.status;
    } catch (e) {
      $('status').textContent = 'ground station unreachable (' + e.message + ')';
      $('status').className = 'stale';
    }
    setTimeout(poll, 200);
  }

  $('commandForm').onsubmit = async (ev) => {
    ev.preventDefault();
    const line = $('command').value;
    const reply = $('reply');
    try {
      const r = await fetch('api/command', { method: 'POST', headers: Object.assign({ 'Content-Type': 'text/plain' }, headers), body: line });
      const body = await r.json();
      if (r.status === 202) {
        reply.textContent = 'queued: ' + body.queued + ' (applied at the next step: see the events)';
        reply.className = 'queued';
        $('command').value = '';
      } else {
        reply.textContent = 'refused: ' + (body.refused || body.error || ('HTTP ' + r.status));
        reply.className = 'refused';
      }
    } catch (e) {
      reply.textContent = 'not sent: ' + e.message;
      reply.className = 'refused';
    }
  };

  loadScenario().then(poll).catch((e) => { $('status').textContent = String(e); });
})();
