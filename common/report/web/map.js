// The top-down map of report.html and of the ground station's dashboard:
// terrain, threat ranges, jammed sectors, tracks coloured by role, the
// backbone links and event markers, on one canvas in the mission's metres
// (x east, y north). It only draws what it is given.
'use strict';

const FormationMap = (() => {
  const ROLE_COLOURS = ['#1f77b4', '#e6550d', '#756bb1'];  // reconnaissance, radar jammer, missile jammer
  const ROLE_NAMES = ['reconnaissance', 'radar jammer', 'missile jammer'];
  const LINK_COLOURS = { ok: '#2ca02c', stretched: '#ff9900', broken: '#d62728', cut: '#7f7f7f' };
  const MARKER_COLOURS = { kill: '#d62728', lost: '#d62728', cut: '#7f7f7f', restore: '#2ca02c',
                           rejoin: '#2ca02c', reconfiguration: '#000000' };

  class Map {
    constructor(canvas) {
      this.canvas = canvas;
      this.bounds = null;
    }

    // Fits the view to a list of [x, y] points (with a margin), keeping 1:1 scale.
    fit(points) {
      let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
      for (const [x, y] of points) {
        if (x == null || y == null) continue;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
      if (!isFinite(x0)) { x0 = -1000; x1 = 1000; y0 = -1000; y1 = 1000; }
      const pad = 0.05 * Math.max(x1 - x0, y1 - y0, 1000);
      this.bounds = { x0: x0 - pad, x1: x1 + pad, y0: y0 - pad, y1: y1 + pad };
    }

    transform() {
      const c = this.canvas, b = this.bounds;
      const scale = Math.min(c.width / (b.x1 - b.x0), c.height / (b.y1 - b.y0));
      const ox = (c.width - scale * (b.x1 - b.x0)) / 2, oy = (c.height - scale * (b.y1 - b.y0)) / 2;
      return { scale, px: (x) => ox + (x - b.x0) * scale, py: (y) => c.height - oy - (y - b.y0) * scale };
    }

    // frame: {threats, sectors, tracks: [{role, points}], uavs: [{id, role, x, y, alive}],
    //         links: [{a: [x, y], b: [x, y], state}], markers: [{kind, x, y}], caption}
    draw(frame) {
      const c = this.canvas, g = c.getContext('2d');
      g.clearRect(0, 0, c.width, c.height);
      g.fillStyle = '#fbfbf7';
      g.fillRect(0, 0, c.width, c.height);
      if (!this.bounds) return;
      const T = this.transform();
      this.drawGrid(g, T);
      for (const th of frame.threats || []) if (th.kind === 'mountain') this.drawMountain(g, T, th);
      for (const s of frame.sectors || []) this.drawSector(g, T, s);
      for (const th of frame.threats || []) if (th.kind !== 'mountain') this.drawSite(g, T, th);
      for (const tr of frame.tracks || []) {
        g.strokeStyle = ROLE_COLOURS[tr.role] || '#444';
        g.globalAlpha = tr.faded ? 0.25 : 0.8;
        g.lineWidth = 1.5;
        g.beginPath();
        let pen = false;
        for (const p of tr.points) {
          if (!p) { pen = false; continue; }
          if (pen) g.lineTo(T.px(p[0]), T.py(p[1])); else g.moveTo(T.px(p[0]), T.py(p[1]));
          pen = true;
        }
        g.stroke();
      }
      g.globalAlpha = 1;
      for (const l of frame.links || []) {
        g.strokeStyle = LINK_COLOURS[l.state] || LINK_COLOURS.ok;
        g.lineWidth = l.state === 'ok' ? 1 : 2;
        g.setLineDash(l.state === 'cut' ? [4, 4] : []);
        g.beginPath();
        g.moveTo(T.px(l.a[0]), T.py(l.a[1]));
        g.lineTo(T.px(l.b[0]), T.py(l.b[1]));
        g.stroke();
      }
      g.setLineDash([]);
      for (const m of frame.markers || []) {
        g.strokeStyle = MARKER_COLOURS[m.kind] || '#000';
        g.lineWidth = 2;
        const x = T.px(m.x), y = T.py(m.y), r = 7;
        g.beginPath();
        g.moveTo(x - r, y - r); g.lineTo(x + r, y + r); g.moveTo(x + r, y - r); g.lineTo(x - r, y + r);
        g.stroke();
      }
      g.font = '11px sans-serif';
      for (const u of frame.uavs || []) {
        const x = T.px(u.x), y = T.py(u.y);
        g.fillStyle = u.alive ? (ROLE_COLOURS[u.role] || '#444') : '#bbbbbb';
        g.strokeStyle = '#000';
        g.lineWidth = 1;
        g.beginPath();
        g.arc(x, y, 5, 0, 2 * Math.PI);
        g.fill();
        g.stroke();
        g.fillStyle = '#000';
        g.fillText(String(u.id), x + 7, y - 6);
      }
      this.drawScale(g, T);
      if (frame.caption) {
        g.fillStyle = '#000';
        g.font = '13px sans-serif';
        g.fillText(frame.caption, 10, 18);
      }
    }

    drawGrid(g, T) {
      const b = this.bounds, span = Math.max(b.x1 - b.x0, b.y1 - b.y0);
      const step = Math.pow(10, Math.floor(Math.log10(span / 4)));
      g.strokeStyle = '#e6e6e0';
      g.lineWidth = 1;
      g.beginPath();
      for (let x = Math.ceil(b.x0 / step) * step; x <= b.x1; x += step) { g.moveTo(T.px(x), 0); g.lineTo(T.px(x), this.canvas.height); }
      for (let y = Math.ceil(b.y0 / step) * step; y <= b.y1; y += step) { g.moveTo(0, T.py(y)); g.lineTo(this.canvas.width, T.py(y)); }
      g.stroke();
    }

    drawScale(g, T) {
      const metres = Math.pow(10, Math.floor(Math.log10(120 / T.scale)));
      const len = metres * T.scale, x = this.canvas.width - len - 20, y = this.canvas.height - 16;
      g.strokeStyle = '#000';
      g.lineWidth = 2;
      g.beginPath(); g.moveTo(x, y); g.lineTo(x + len, y); g.stroke();
      g.fillStyle = '#000';
      g.font = '11px sans-serif';
      g.fillText(metres >= 1000 ? (metres / 1000) + ' km' : metres + ' m', x, y - 5);
    }

    drawMountain(g, T, th) {
      g.fillStyle = 'rgba(140, 110, 70, ' + Math.min(0.65, 0.2 + th.height / 4000) + ')';
      g.strokeStyle = '#6b4f2a';
      g.lineWidth = 1;
      g.beginPath();
      th.polygon.forEach(([x, y], k) => (k ? g.lineTo(T.px(x), T.py(y)) : g.moveTo(T.px(x), T.py(y))));
      g.closePath();
      g.fill();
      g.stroke();
      g.fillStyle = '#3d2d18';
      g.font = '11px sans-serif';
      g.fillText(th.id + ' ' + Math.round(th.height) + ' m', T.px(th.x) - 20, T.py(th.y));
    }

    drawSite(g, T, th) {
      const radar = th.kind === 'radar';
      g.strokeStyle = radar ? '#d62728' : '#8c1d40';
      g.fillStyle = radar ? 'rgba(214, 39, 40, 0.06)' : 'rgba(140, 29, 64, 0.08)';
      g.lineWidth = 1.5;
      g.setLineDash(radar ? [] : [8, 4]);
      g.beginPath();
      g.arc(T.px(th.x), T.py(th.y), th.range * T.scale, 0, 2 * Math.PI);
      g.fill();
      g.stroke();
      if (radar && th.jammed_range > 0) {
        g.setLineDash([2, 3]);
        g.beginPath();
        g.arc(T.px(th.x), T.py(th.y), th.jammed_range * T.scale, 0, 2 * Math.PI);
        g.stroke();
      }
      g.setLineDash([]);
      g.fillStyle = g.strokeStyle;
      g.fillRect(T.px(th.x) - 4, T.py(th.y) - 4, 8, 8);
      g.font = '11px sans-serif';
      g.fillText(th.id, T.px(th.x) + 6, T.py(th.y) + 12);
    }

    // s: [jammer, threat, site x, site y, bearing, half angle, inner, outer]
    drawSector(g, T, s) {
      const [, , x, y, bearing, half, inner, outer] = s;
      // Canvas angles run clockwise (y down): negate the bearing.
      g.fillStyle = 'rgba(255, 200, 0, 0.22)';
      g.strokeStyle = 'rgba(200, 150, 0, 0.6)';
      g.lineWidth = 1;
      g.beginPath();
      g.arc(T.px(x), T.py(y), outer * T.scale, -bearing - half, -bearing + half);
      g.arc(T.px(x), T.py(y), inner * T.scale, -bearing + half, -bearing - half, true);
      g.closePath();
      g.fill();
      g.stroke();
    }
  }

  return { Map, ROLE_COLOURS, ROLE_NAMES, LINK_COLOURS };
})();
