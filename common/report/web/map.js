// The top-down map of report.html and of the ground station's dashboard:
// terrain, threat ranges, jammed sectors, tracks, the backbone links and
// event markers, on one canvas in the mission's metres (x east, y north),
// with coordinates on its edges. One colour per UAV (the charts' too), its
// role as the marker's shape. The wheel zooms about the pointer, a drag
// pans, a double click fits the whole mission again; `follow` keeps one UAV
// in the middle. It only draws what it is given.
'use strict';

const FormationMap = (() => {
  const ROLE_NAMES = ['reconnaissance', 'radar jammer', 'missile jammer'];
  const ROLE_SHAPES = ['circle', 'triangle', 'square'];
  // One colour per UAV, by its place in the scenario (d3's category20 order).
  const UAV_COLOURS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f',
                       '#bcbd22', '#17becf', '#393b79', '#637939', '#8c6d31', '#843c39', '#7b4173', '#3182bd'];
  const uavColour = (index) => UAV_COLOURS[index % UAV_COLOURS.length];
  const LINK_COLOURS = { ok: '#2ca02c', stretched: '#ff9900', broken: '#d62728', cut: '#7f7f7f' };
  const MARKER_COLOURS = { kill: '#d62728', lost: '#d62728', cut: '#7f7f7f', restore: '#2ca02c',
                           rejoin: '#2ca02c', reconfiguration: '#000000' };

  // A marker of `shape` at (x, y), radius r, on the current path.
  function shapePath(g, shape, x, y, r) {
    g.beginPath();
    if (shape === 'triangle') {
      g.moveTo(x, y - 1.25 * r); g.lineTo(x + 1.1 * r, y + 0.75 * r); g.lineTo(x - 1.1 * r, y + 0.75 * r); g.closePath();
    } else if (shape === 'square') {
      g.rect(x - r, y - r, 2 * r, 2 * r);
    } else {
      g.arc(x, y, r, 0, 2 * Math.PI);
    }
  }

  class Map {
    constructor(canvas) {
      this.canvas = canvas;
      this.bounds = null;   // the view
      this.home = null;     // the fitted view a double click returns to
      this.follow = null;   // a UAV id to keep in the middle, or null
      this.redraw = null;   // set by the page: draws the current frame again
      this.last = null;     // what the last draw put where (for the page tests)
      this.listen();
    }

    // Wheel: zoom about the pointer; drag: pan; double click: fit again.
    listen() {
      const c = this.canvas;
      if (!c.addEventListener) return;
      const toWorld = (ev) => {
        const r = c.getBoundingClientRect(), T = this.transform();
        const px = (ev.clientX - r.left) * (c.width / r.width), py = (ev.clientY - r.top) * (c.height / r.height);
        return [T.wx(px), T.wy(py)];
      };
      c.addEventListener('wheel', (ev) => {
        if (!this.bounds) return;
        ev.preventDefault();
        const [x, y] = toWorld(ev), k = Math.exp(Math.sign(ev.deltaY) * 0.15), b = this.bounds;
        this.bounds = { x0: x + (b.x0 - x) * k, x1: x + (b.x1 - x) * k, y0: y + (b.y0 - y) * k, y1: y + (b.y1 - y) * k };
        if (this.redraw) this.redraw();
      }, { passive: false });
      let drag = null;
      c.addEventListener('mousedown', (ev) => { drag = toWorld(ev); });
      window.addEventListener('mouseup', () => { drag = null; });
      c.addEventListener('mousemove', (ev) => {
        if (!drag || !this.bounds) return;
        const [x, y] = toWorld(ev), b = this.bounds, dx = drag[0] - x, dy = drag[1] - y;
        this.bounds = { x0: b.x0 + dx, x1: b.x1 + dx, y0: b.y0 + dy, y1: b.y1 + dy };
        if (this.redraw) this.redraw();
      });
      c.addEventListener('dblclick', () => {
        if (!this.home) return;
        this.bounds = Object.assign({}, this.home);
        if (this.redraw) this.redraw();
      });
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
      this.home = Object.assign({}, this.bounds);
    }

    // The view's width in metres (for the page tests and the scale bar).
    span() { return this.bounds ? this.bounds.x1 - this.bounds.x0 : 0; }

    transform() {
      const c = this.canvas, b = this.bounds;
      const scale = Math.min(c.width / (b.x1 - b.x0), c.height / (b.y1 - b.y0));
      const ox = (c.width - scale * (b.x1 - b.x0)) / 2, oy = (c.height - scale * (b.y1 - b.y0)) / 2;
      return { scale, px: (x) => ox + (x - b.x0) * scale, py: (y) => c.height - oy - (y - b.y0) * scale,
               wx: (px) => b.x0 + (px - ox) / scale, wy: (py) => b.y0 + (c.height - oy - py) / scale };
    }

    // frame: {threats, sectors, tracks: [{colour, points, faded}], uavs: [{id, role, colour, x, y, alive}],
    //         links: [{a: [x, y], b: [x, y], state}], markers: [{kind, x, y, label}], caption}
    draw(frame) {
      const c = this.canvas, g = c.getContext('2d');
      g.clearRect(0, 0, c.width, c.height);
      g.fillStyle = '#fbfbf7';
      g.fillRect(0, 0, c.width, c.height);
      if (!this.bounds) return;
      if (this.follow != null) {
        const u = (frame.uavs || []).find((v) => v.id === this.follow);
        if (u) {
          const b = this.bounds, hx = (b.x1 - b.x0) / 2, hy = (b.y1 - b.y0) / 2;
          this.bounds = { x0: u.x - hx, x1: u.x + hx, y0: u.y - hy, y1: u.y + hy };
        }
      }
      const T = this.transform();
      this.last = { uavs: [], labels: [], ticks: [], markers: [] };
      this.drawGrid(g, T);
      // Threat names go through the label placer below, as the others do.
      const siteLabels = [];
      for (const th of frame.threats || []) if (th.kind === 'mountain') siteLabels.push(this.drawMountain(g, T, th));
      for (const s of frame.sectors || []) this.drawSector(g, T, s);
      for (const th of frame.threats || []) if (th.kind !== 'mountain') siteLabels.push(this.drawSite(g, T, th));
      for (const tr of frame.tracks || []) {
        g.strokeStyle = tr.colour || '#444';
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
      // Labels placed where they overlap no other label nor marker.
      const boxes = siteLabels.filter((l) => l.box).map((l) => l.box);
      const free = (b) => b.x0 >= 0 && b.y0 >= 0 && b.x1 <= c.width && b.y1 <= c.height &&
                          boxes.every((o) => b.x1 <= o.x0 || b.x0 >= o.x1 || b.y1 <= o.y0 || b.y0 >= o.y1);
      const place = (text, x, y, font) => {
        g.font = font;
        const w = g.measureText(text).width, h = 12;
        for (const d of [8, 16, 26, 38]) {
          for (const [ox, oy] of [[d, -d], [d, d + h], [-d - w, -d], [-d - w, d + h], [-w / 2, -d - 2], [-w / 2, d + h + 2]]) {
            const b = { x0: x + ox - 1, y0: y + oy - h, x1: x + ox + w + 1, y1: y + oy + 2 };
            if (free(b)) { boxes.push(b); return [x + ox, y + oy, b]; }
          }
        }
        return null;  // no free place: the marker stands without its label
      };
      for (const m of frame.markers || []) {
        const x = T.px(m.x), y = T.py(m.y), r = 9;
        g.strokeStyle = MARKER_COLOURS[m.kind] || '#000';
        g.lineWidth = 3;
        g.beginPath();
        g.moveTo(x - r, y - r); g.lineTo(x + r, y + r); g.moveTo(x + r, y - r); g.lineTo(x - r, y + r);
        g.stroke();
        boxes.push({ x0: x - r, y0: y - r, x1: x + r, y1: y + r });
        this.last.markers.push({ kind: m.kind, x, y });
      }
      for (const u of frame.uavs || []) {
        const x = T.px(u.x), y = T.py(u.y);
        g.fillStyle = u.alive ? (u.colour || '#444') : '#bbbbbb';
        g.strokeStyle = '#000';
        g.lineWidth = 1;
        shapePath(g, ROLE_SHAPES[u.role] || 'circle', x, y, 6);
        g.fill();
        g.stroke();
        boxes.push({ x0: x - 7, y0: y - 8, x1: x + 7, y1: y + 7 });
        this.last.uavs.push({ id: u.id, x, y, colour: u.colour, shape: ROLE_SHAPES[u.role] || 'circle' });
      }
      for (const m of frame.markers || []) {
        if (!m.label) continue;
        const at = place(m.label, T.px(m.x), T.py(m.y), 'bold 11px sans-serif');
        if (!at) continue;
        g.fillStyle = MARKER_COLOURS[m.kind] || '#000';
        g.fillText(m.label, at[0], at[1]);
        this.last.labels.push(Object.assign({ text: m.label }, at[2]));
      }
      // Threat names after the events' labels, before the UAVs' (which
      // move, and find another place from step to step).
      for (const l of siteLabels) {
        const at = place(l.text, l.x, l.y, '11px sans-serif');
        if (!at) continue;
        g.fillStyle = l.colour;
        g.fillText(l.text, at[0], at[1]);
        this.last.labels.push(Object.assign({ text: l.text, threat: true }, at[2]));
      }
      for (const u of frame.uavs || []) {
        const at = place(String(u.id), T.px(u.x), T.py(u.y), '11px sans-serif');
        if (!at) continue;
        g.fillStyle = '#000';
        g.fillText(String(u.id), at[0], at[1]);
        this.last.labels.push(Object.assign({ text: String(u.id) }, at[2]));
      }
      this.drawAxes(g, T);
      this.drawScale(g, T);
      if (frame.caption) {
        g.fillStyle = '#000';
        g.font = '13px sans-serif';
        g.fillText(frame.caption, 10, 18);
      }
    }

    drawGrid(g, T) {
      const b = this.bounds, step = this.gridStep();
      g.strokeStyle = '#e6e6e0';
      g.lineWidth = 1;
      g.beginPath();
      for (let x = Math.ceil(b.x0 / step) * step; x <= b.x1; x += step) { g.moveTo(T.px(x), 0); g.lineTo(T.px(x), this.canvas.height); }
      for (let y = Math.ceil(b.y0 / step) * step; y <= b.y1; y += step) { g.moveTo(0, T.py(y)); g.lineTo(this.canvas.width, T.py(y)); }
      g.stroke();
    }

    // Coordinates of the grid lines along the bottom and left edges [km].
    drawAxes(g, T) {
      const b = this.bounds, step = this.gridStep();
      const km = (v) => `${Number((v / 1000).toPrecision(6))} km`;
      g.font = '10px sans-serif';
      g.fillStyle = '#555';
      for (let x = Math.ceil(b.x0 / step) * step; x <= b.x1; x += step) {
        const px = T.px(x);
        if (px < 30 || px > this.canvas.width - 30) continue;
        g.fillText(km(x), px + 2, this.canvas.height - 4);
        this.last.ticks.push({ axis: 'x', value: x, px });
      }
      for (let y = Math.ceil(b.y0 / step) * step; y <= b.y1; y += step) {
        const py = T.py(y);
        if (py < 30 || py > this.canvas.height - 30) continue;
        g.fillText(km(y), 3, py - 2);
        this.last.ticks.push({ axis: 'y', value: y, py });
      }
    }

    gridStep() {
      const b = this.bounds, span = Math.max(b.x1 - b.x0, b.y1 - b.y0);
      const p = Math.pow(10, Math.floor(Math.log10(span / 4)));
      return span / p > 20 ? 2 * p : p;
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
      // Its name and height, placed by draw() about the footprint's centre.
      return { text: th.id + ' ' + Math.round(th.height) + ' m', x: T.px(th.x), y: T.py(th.y), colour: '#3d2d18' };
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
      const x = T.px(th.x), y = T.py(th.y);
      g.fillRect(x - 4, y - 4, 8, 8);
      // Its name, placed by draw() about the site; the site's square is kept clear.
      return { text: th.id, x, y, colour: g.strokeStyle, box: { x0: x - 5, y0: y - 5, x1: x + 5, y1: y + 5 } };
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

  return { Map, UAV_COLOURS, uavColour, ROLE_NAMES, ROLE_SHAPES, LINK_COLOURS };
})();
