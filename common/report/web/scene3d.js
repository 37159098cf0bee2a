// The 3D view of report.html: the terrain (each mountain's footprint
// prism, the terrain the model flies over: docs/model.md), the radar and
// missile domes, and each UAV's track and marker, in the mission's metres
// (x east, y north, z up). Heights are drawn exaggerated (`exaggeration`,
// shown on the page), since a mission spans tens of kilometres and its
// altitudes hundreds of metres. A drag orbits, the wheel zooms, a double
// click returns to the whole mission. Drawn with three.js (npm), bundled
// into one script at build time (common/report/CMakeLists.txt); it draws
// only what it is given.
import {
  AmbientLight, BufferGeometry, Color, DirectionalLight, DoubleSide, EdgesGeometry, ExtrudeGeometry,
  Float32BufferAttribute, Group, Line, LineBasicMaterial, LineSegments, Mesh, MeshBasicMaterial,
  MeshLambertMaterial, PerspectiveCamera, PlaneGeometry, Scene, Shape, SphereGeometry, Vector3, WebGLRenderer,
} from 'three';

const THREAT_COLOURS = { radar: 0xd62728, missile: 0x8c1d40 };
const GROUND = 0xeeeee4, MOUNTAIN = 0x8c6e46;

export class Scene3D {
  // canvas: the page's canvas; mission: {uavs: [{id, colour}], threats (all
  // versions' threats, for the view's extent), tracks: [[[x, y, z] | null]]}.
  constructor(canvas, mission, exaggeration) {
    this.canvas = canvas;
    this.exaggeration = exaggeration;
    // preserveDrawingBuffer: the page tests read the drawn pixels back.
    this.renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setSize(canvas.width, canvas.height, false);
    this.scene = new Scene();
    this.scene.background = new Color(0xf7f9fc);
    this.scene.add(new AmbientLight(0xffffff, 1.6));
    const sun = new DirectionalLight(0xffffff, 1.4);
    sun.position.set(-0.4, -0.6, 1);
    this.scene.add(sun);
    // z up: the mission's frame as it is, heights scaled in one group.
    this.world = new Group();
    this.world.scale.set(1, 1, exaggeration);
    this.scene.add(this.world);
    this.camera = new PerspectiveCamera(40, canvas.width / canvas.height, 10, 1e7);
    this.camera.up.set(0, 0, 1);

    const extent = this.extentOf(mission);
    this.centre = new Vector3((extent.x0 + extent.x1) / 2, (extent.y0 + extent.y1) / 2, 0);
    this.size = Math.max(extent.x1 - extent.x0, extent.y1 - extent.y0, 1000);
    const ground = new Mesh(new PlaneGeometry(1.2 * this.size, 1.2 * this.size),
                            new MeshLambertMaterial({ color: GROUND }));
    ground.position.copy(this.centre);
    this.world.add(ground);

    this.threatGroup = new Group();
    this.world.add(this.threatGroup);
    this.threatKey = null;
    // One line per UAV over the whole mission; drawRange shows what was
    // flown by the current step (trackIndex: each step's vertex, or −1).
    this.trackIndex = [];
    this.tracks = mission.tracks.map((points, c) => {
      const geometry = new BufferGeometry();
      const xyz = [];
      const index = [];
      for (const p of points) {
        index.push(p ? xyz.length / 3 : -1);
        if (p) xyz.push(p[0], p[1], p[2]);
      }
      this.trackIndex.push(index);
      geometry.setAttribute('position', new Float32BufferAttribute(xyz, 3));
      const line = new Line(geometry, new LineBasicMaterial({ color: mission.uavs[c].colour }));
      this.world.add(line);
      return line;
    });
    // Markers are spheres of a fixed size on screen (rescaled per draw),
    // outside the exaggerated group so they stay round, and drawn last over
    // everything: a UAV inside a dome keeps its own colour (transparent, so
    // it is drawn in the pass after the domes, last by its renderOrder).
    this.markers = mission.uavs.map((u) => {
      const m = new Mesh(new SphereGeometry(1, 16, 12), new MeshBasicMaterial({ color: u.colour, depthTest: false, transparent: true }));
      m.renderOrder = 10;
      this.scene.add(m);
      return m;
    });
    this.last = null;  // what the last draw put where (for the page tests)
    this.home();
    this.listen();
  }

  extentOf(mission) {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    const add = (x, y) => { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
    for (const tr of mission.tracks) for (const p of tr) if (p) add(p[0], p[1]);
    for (const th of mission.threats) {
      if (th.kind === 'mountain') th.polygon.forEach(([x, y]) => add(x, y));
      else { add(th.x - th.range, th.y - th.range); add(th.x + th.range, th.y + th.range); }
    }
    if (!isFinite(x0)) return { x0: -1000, x1: 1000, y0: -1000, y1: 1000 };
    return { x0, x1, y0, y1 };
  }

  // The whole mission from the south-south-west, looking down at 40 degrees.
  home() {
    this.azimuth = -Math.PI / 2 - 0.6;
    this.elevation = 0.7;
    this.distance = 1.5 * this.size;
    this.target = this.centre.clone();
  }

  placeCamera() {
    const c = Math.cos(this.elevation);
    this.camera.position.set(this.target.x + this.distance * c * Math.cos(this.azimuth),
                             this.target.y + this.distance * c * Math.sin(this.azimuth),
                             this.target.z + this.distance * Math.sin(this.elevation));
    this.camera.lookAt(this.target);
    this.camera.updateMatrixWorld();
  }

  listen() {
    const c = this.canvas;
    let drag = null;
    c.addEventListener('mousedown', (ev) => { drag = [ev.clientX, ev.clientY]; });
    window.addEventListener('mouseup', () => { drag = null; });
    c.addEventListener('mousemove', (ev) => {
      if (!drag) return;
      this.azimuth -= 0.008 * (ev.clientX - drag[0]);
      this.elevation = Math.min(1.5, Math.max(0.05, this.elevation + 0.008 * (ev.clientY - drag[1])));
      drag = [ev.clientX, ev.clientY];
      if (this.redraw) this.redraw();
    });
    c.addEventListener('wheel', (ev) => {
      ev.preventDefault();
      this.distance = Math.min(5 * this.size, Math.max(200, this.distance * Math.exp(Math.sign(ev.deltaY) * 0.15)));
      if (this.redraw) this.redraw();
    }, { passive: false });
    c.addEventListener('dblclick', () => { this.home(); if (this.redraw) this.redraw(); });
  }

  // The threats active now: rebuilt only when the set changes.
  setThreats(threats) {
    const key = JSON.stringify(threats.map((th) => [th.id, th.kind, th.x, th.y, th.range, th.height]));
    if (key === this.threatKey) return;
    this.threatKey = key;
    for (const child of [...this.threatGroup.children]) {
      this.threatGroup.remove(child);
      child.geometry.dispose();
    }
    this.counts = { mountains: 0, domes: 0 };
    for (const th of threats) {
      if (th.kind === 'mountain') {
        const shape = new Shape(th.polygon.map(([x, y]) => ({ x, y })));
        const geometry = new ExtrudeGeometry(shape, { depth: th.height, bevelEnabled: false });
        this.threatGroup.add(new Mesh(geometry, new MeshLambertMaterial({ color: MOUNTAIN })));
        const edges = new LineSegments(new EdgesGeometry(geometry), new LineBasicMaterial({ color: 0x4a3720 }));
        this.threatGroup.add(edges);
        ++this.counts.mountains;
      } else {
        const colour = THREAT_COLOURS[th.kind] || 0x444444;
        // The upper half of the range's sphere around the site.
        const geometry = new SphereGeometry(th.range, 32, 12, 0, 2 * Math.PI, 0, Math.PI / 2);
        geometry.rotateX(Math.PI / 2);  // the sphere's pole from y to z
        const dome = new Mesh(geometry, new MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.07,
                                                                side: DoubleSide, depthWrite: false }));
        dome.position.set(th.x, th.y, th.z || 0);
        this.threatGroup.add(dome);
        const wire = new LineSegments(new EdgesGeometry(geometry, 20), new LineBasicMaterial({ color: colour, transparent: true, opacity: 0.5 }));
        wire.position.copy(dome.position);
        this.threatGroup.add(wire);
        ++this.counts.domes;
      }
    }
  }

  // step: the index into each track; uavs: [{index, x, y, z, alive}].
  draw(step, threats, uavs) {
    this.setThreats(threats);
    this.tracks.forEach((line, c) => {
      const index = this.trackIndex[c];
      let n = 0;
      for (let j = Math.min(step, index.length - 1); j >= 0; --j) if (index[j] >= 0) { n = index[j] + 1; break; }
      line.geometry.setDrawRange(0, n);
    });
    this.placeCamera();
    const W = this.canvas.width, H = this.canvas.height;
    const drawn = [];
    const pixelsPerMetre = (p) => H / (2 * Math.tan((this.camera.fov * Math.PI) / 360) * this.camera.position.distanceTo(p));
    this.markers.forEach((m, c) => {
      const u = uavs.find((v) => v.index === c);
      m.visible = Boolean(u);
      if (!u) return;
      m.position.set(u.x, u.y, u.z * this.exaggeration);
      m.scale.setScalar(5 / pixelsPerMetre(m.position));
      m.material.color.set(u.alive ? this.markerColour(c) : 0xbbbbbb);
      const ndc = m.position.clone().project(this.camera);
      drawn.push({ index: c, x: (ndc.x + 1) / 2 * W, y: (1 - ndc.y) / 2 * H, visible: ndc.z < 1 });
    });
    this.renderer.render(this.scene, this.camera);
    this.last = { uavs: drawn, tracks: this.tracks.map((l) => l.geometry.drawRange.count), ...this.counts,
                  distance: this.distance, azimuth: this.azimuth };
  }

  markerColour(c) { return this.tracks[c].material.color.getHex(); }
}
