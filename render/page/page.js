// The 3D page of `palletctl render ... -o OUT.html` (render/html_page.cc
// inlines this file after three.js and OrbitControls from Debian's
// libjs-three, and the scene as JSON in <script id="palletplan-scene">).
//
// Contract with tests and tools:
//   document.body.dataset.ready      "1" once the first frame is drawn,
//                                    "error" (with dataset.error) when it cannot be
//   document.body.dataset.boxesDrawn boxes in the last frame drawn
//   document.body.dataset.panel      index of the pallet (or bin) shown
//   document.body.dataset.readyMs    ms from navigation start to the ready marker
//   window.palletplan                {setPanel(i), setStep(k, animate), boxesDrawn(),
//                                     screenPoint(i), pick(x, y), info()}
// Plan frame: x along the pallet length, y along its width, z up (camera.up).
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('palletplan-scene').textContent);
  var body = document.body;
  var SHADE = { pz: 1.0, nz: 0.55, px: 0.72, nx: 0.72, py: 0.86, ny: 0.86 };
  // Box faces: corner indices (bit 0: x max, bit 1: y max, bit 2: z max),
  // counter-clockwise seen from outside.
  var FACES = [[0, 4, 6, 2, 'nx'], [1, 3, 7, 5, 'px'], [0, 1, 5, 4, 'ny'],
               [2, 6, 7, 3, 'py'], [0, 2, 3, 1, 'nz'], [4, 5, 7, 6, 'pz']];
  var EDGES = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7],
               [0, 4], [1, 5], [2, 6], [3, 7]];
  var APPROACH = { FRONT_RIGHT: [1, 1], FRONT_LEFT: [-1, 1], BACK_RIGHT: [1, -1],
                   BACK_LEFT: [-1, -1], FRONT: [0, 1] };

  function fail(message) {
    body.dataset.ready = 'error';
    body.dataset.error = message;
    document.getElementById('message').textContent = message;
  }

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    fail('WebGL is not available: ' + e.message);
    return;
  }
  var container = document.getElementById('view');
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(container.clientWidth, container.clientHeight);
  renderer.setClearColor(0xf4f4f2);
  container.appendChild(renderer.domElement);

  var camera = new THREE.PerspectiveCamera(35, container.clientWidth / container.clientHeight, 1, 1e6);
  camera.up.set(0, 0, 1);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', draw);

  var world = null;   // THREE.Scene of the panel shown
  var state = { panel: 0, step: 0, flyer: null, anim: null, selected: -1, playing: null };
  var labels = [];    // {el, pos: THREE.Vector3, until: box index visible from}

  function colour(hex) { var c = new THREE.Color(hex); return [c.r, c.g, c.b]; }

  function corners(b) {
    var out = [];
    for (var i = 0; i < 8; ++i) {
      out.push([i & 1 ? b.x + b.sx : b.x, i & 2 ? b.y + b.sy : b.y, i & 4 ? b.z + b.sz : b.z]);
    }
    return out;
  }

  // One merged mesh and one merged edge set for `boxes`, in their order, so
  // that a draw range of the first k boxes is the load after k steps.
  function boxGeometry(boxes, edgeHex) {
    var pos = new Float32Array(boxes.length * 108), col = new Float32Array(boxes.length * 108);
    var epos = new Float32Array(boxes.length * 72), ecol = new Float32Array(boxes.length * 72);
    var e = colour(edgeHex), p = 0, q = 0;
    boxes.forEach(function (b) {
      var c = corners(b), rgb = colour(b.colour);
      FACES.forEach(function (f) {
        var s = SHADE[f[4]];
        [f[0], f[1], f[2], f[0], f[2], f[3]].forEach(function (k) {
          pos[p] = c[k][0]; pos[p + 1] = c[k][1]; pos[p + 2] = c[k][2];
          col[p] = rgb[0] * s; col[p + 1] = rgb[1] * s; col[p + 2] = rgb[2] * s;
          p += 3;
        });
      });
      EDGES.forEach(function (ed) {
        ed.forEach(function (k) {
          epos[q] = c[k][0]; epos[q + 1] = c[k][1]; epos[q + 2] = c[k][2];
          ecol[q] = e[0]; ecol[q + 1] = e[1]; ecol[q + 2] = e[2];
          q += 3;
        });
      });
    });
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    var eg = new THREE.BufferGeometry();
    eg.setAttribute('position', new THREE.BufferAttribute(epos, 3));
    eg.setAttribute('color', new THREE.BufferAttribute(ecol, 3));
    var mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({
      vertexColors: THREE.VertexColors, polygonOffset: true, polygonOffsetFactor: 1,
      polygonOffsetUnits: 1 }));
    var lines = new THREE.LineSegments(eg, new THREE.LineBasicMaterial({ vertexColors: THREE.VertexColors }));
    return { mesh: mesh, lines: lines };
  }

  function label(text, cls, pos, from) {
    var el = document.createElement('div');
    el.className = 'label ' + cls;
    el.textContent = text;
    document.getElementById('labels').appendChild(el);
    labels.push({ el: el, pos: pos, from: from });
  }

  function buildPanel(i) {
    var panel = data.panels[i];
    world = new THREE.Scene();
    document.getElementById('labels').innerHTML = '';
    labels = [];
    var L = panel.length, W = panel.width, H = panel.height_limit, top = 0;
    panel.boxes.forEach(function (b) { top = Math.max(top, b.z + b.sz); });
    var deck = panel.deck > 0 ? { x: 0, y: 0, z: -panel.deck, sx: L, sy: W, sz: panel.deck, colour: '#c8a878' }
                              : { x: 0, y: 0, z: -2, sx: L, sy: W, sz: 2, colour: '#d9d2c0' };
    var d = boxGeometry([deck], '#6b5434');
    world.add(d.mesh); world.add(d.lines);
    var g = boxGeometry(panel.boxes, '#333333');
    world.add(g.mesh); world.add(g.lines);
    state.mesh = g.mesh; state.lines = g.lines;
    if (H > 0) {  // the height limit: the L x W x H envelope, dashed
      var env = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(L, W, H)),
                                       new THREE.LineDashedMaterial({ color: 0xc0392b, dashSize: 40, gapSize: 30 }));
      env.position.set(L / 2, W / 2, H / 2);
      env.computeLineDistances();
      world.add(env);
    }
    // Transport levels: an arrow per direction out of the deck's edge.
    var maxG = 0.5;
    panel.transport.forEach(function (t) { maxG = Math.max(maxG, t.held_g); });
    panel.transport.forEach(function (t) {
      var dir = { '+x': [1, 0], '-x': [-1, 0], '+y': [0, 1], '-y': [0, -1] }[t.direction];
      if (!dir) return;
      var origin = new THREE.Vector3(L / 2 + dir[0] * L / 2, W / 2 + dir[1] * W / 2, 0);
      var len = 0.35 * Math.max(L, W) * t.held_g / maxG;
      if (len > 1) {
        var head = 0.05 * Math.max(L, W);
        world.add(new THREE.ArrowHelper(new THREE.Vector3(dir[0], dir[1], 0), origin, len, 0x1f4e79,
                                        Math.min(len * 0.5, head * 1.5), head));
      }
      var off = len + 0.08 * Math.max(L, W);
      var tip = origin.clone().add(new THREE.Vector3(dir[0] * off, dir[1] * off, 0));
      label(t.direction + ' ' + t.held_g.toFixed(2) + ' g', 'transport', tip, 0);
    });
    // UNSTABLE: the first mover and the largest displacements get a label.
    var moved = [];
    panel.boxes.forEach(function (b, k) { if (b.moved) moved.push(k); });
    moved.sort(function (a, b) {
      if ((a === panel.first_moved) !== (b === panel.first_moved)) return a === panel.first_moved ? -1 : 1;
      return panel.boxes[b].displacement_mm - panel.boxes[a].displacement_mm;
    });
    moved.slice(0, 30).forEach(function (k) {
      var b = panel.boxes[k];
      label((k === panel.first_moved ? 'first mover ' : '') + 'seq ' + b.seq + ': ' +
            b.displacement_mm.toFixed(1) + ' mm', 'moved',
            new THREE.Vector3(b.x + b.sx / 2, b.y + b.sy / 2, b.z + b.sz), k + 1);
    });
    var target = new THREE.Vector3(L / 2, W / 2, Math.max(top, 1) / 2);
    var size = Math.max(L, W, top, H, 1);
    controls.target.copy(target);
    camera.position.set(target.x + 1.7 * size, target.y + 1.7 * size, target.z + 1.5 * size);
    camera.near = size / 100; camera.far = size * 50;
    camera.updateProjectionMatrix();
    controls.update();
    state.selected = -1;
    if (state.highlight) state.highlight = null;
    document.getElementById('info').textContent = 'Click a box for its details.';
  }

  function setDrawn(k) {
    state.mesh.geometry.setDrawRange(0, k * 36);
    state.lines.geometry.setDrawRange(0, k * 24);
  }

  function boxesDrawn() { return state.step; }

  function draw() {
    var w = container.clientWidth, h = container.clientHeight;
    labels.forEach(function (l) {
      var v = l.pos.clone().project(camera);
      var show = l.from <= state.step && v.z < 1;
      l.el.style.display = show ? '' : 'none';
      if (show) {
        l.el.style.left = ((v.x + 1) / 2 * w) + 'px';
        l.el.style.top = ((1 - v.y) / 2 * h) + 'px';
      }
    });
    renderer.render(world, camera);
    body.dataset.boxesDrawn = String(boxesDrawn());
  }

  function stopAnimation() {
    if (state.anim) cancelAnimationFrame(state.anim.frame);
    if (state.flyer) world.remove(state.flyer);
    state.anim = null; state.flyer = null;
  }

  // Shows the load after `k` boxes; with `animate`, box k comes in from its
  // approach side (from above without a robot model).
  function setStep(k, animate, done) {
    var panel = data.panels[state.panel];
    k = Math.max(0, Math.min(panel.boxes.length, k | 0));
    stopAnimation();
    state.step = k;
    document.getElementById('step').value = k;
    document.getElementById('steplabel').textContent = k + ' / ' + panel.boxes.length;
    if (!animate || k === 0) {
      setDrawn(k);
      draw();
      if (done) done();
      return;
    }
    var b = panel.boxes[k - 1];
    setDrawn(k - 1);
    var side = (panel.robot && APPROACH[b.approach]) || [0, 0];
    var dir = new THREE.Vector3(side[0], side[1], 1).normalize();
    var reach = 0.8 * Math.max(panel.length, panel.width);
    var g = boxGeometry([b], '#333333');
    state.flyer = new THREE.Group();
    state.flyer.add(g.mesh); state.flyer.add(g.lines);
    world.add(state.flyer);
    var start = performance.now(), duration = state.playing ? state.playing.ms : 450;
    function frame(now) {
      var t = Math.min(1, (now - start) / duration), ease = 1 - Math.pow(1 - t, 3);
      state.flyer.position.copy(dir).multiplyScalar(reach * (1 - ease));
      if (t < 1) {
        state.anim.frame = requestAnimationFrame(frame);
        draw();
      } else {
        stopAnimation();
        setDrawn(k);
        draw();
        if (done) done();
      }
    }
    state.anim = { frame: requestAnimationFrame(frame) };
    draw();
  }

  function play() {
    var panel = data.panels[state.panel];
    if (state.playing) { state.playing = null; document.getElementById('play').textContent = 'play'; return; }
    var ms = Math.max(40, Math.min(450, 30000 / Math.max(1, panel.boxes.length)));
    state.playing = { ms: ms };
    document.getElementById('play').textContent = 'stop';
    var k = state.step >= panel.boxes.length ? 0 : state.step;
    setStep(k, false);
    (function next() {
      if (!state.playing) return;
      if (state.step >= panel.boxes.length) { play(); return; }
      setStep(state.step + 1, true, next);
    })();
  }

  // Nearest box (index) under client point (x, y) among those drawn, or -1.
  function pick(x, y) {
    var rect = renderer.domElement.getBoundingClientRect();
    var ndc = new THREE.Vector2((x - rect.left) / rect.width * 2 - 1, -(y - rect.top) / rect.height * 2 + 1);
    var ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, camera);
    var o = ray.ray.origin, d = ray.ray.direction, best = -1, bestT = Infinity;
    var boxes = data.panels[state.panel].boxes;
    for (var i = 0; i < state.step; ++i) {
      var b = boxes[i], t0 = -Infinity, t1 = Infinity;
      var lo = [b.x, b.y, b.z], hi = [b.x + b.sx, b.y + b.sy, b.z + b.sz], oa = [o.x, o.y, o.z], da = [d.x, d.y, d.z];
      for (var a = 0; a < 3 && t0 <= t1; ++a) {
        if (Math.abs(da[a]) < 1e-12) {
          if (oa[a] < lo[a] || oa[a] > hi[a]) t0 = Infinity;
          continue;
        }
        var ta = (lo[a] - oa[a]) / da[a], tb = (hi[a] - oa[a]) / da[a];
        t0 = Math.max(t0, Math.min(ta, tb)); t1 = Math.min(t1, Math.max(ta, tb));
      }
      if (t0 <= t1 && t0 > 0 && t0 < bestT) { bestT = t0; best = i; }
    }
    return best;
  }

  function select(i) {
    var panel = data.panels[state.panel];
    if (state.highlight) { world.remove(state.highlight); state.highlight = null; }
    state.selected = i;
    var info = document.getElementById('info');
    if (i < 0) { info.textContent = 'No box there.'; draw(); return; }
    var b = panel.boxes[i];
    info.textContent = b.info;
    var g = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(b.sx + 6, b.sy + 6, b.sz + 6)),
                                   new THREE.LineBasicMaterial({ color: 0xffd400 }));
    g.position.set(b.x + b.sx / 2, b.y + b.sy / 2, b.z + b.sz / 2);
    state.highlight = g;
    world.add(g);
    draw();
  }

  function screenPoint(i) {
    var b = data.panels[state.panel].boxes[i];
    var v = new THREE.Vector3(b.x + b.sx / 2, b.y + b.sy / 2, b.z + b.sz).project(camera);
    var rect = renderer.domElement.getBoundingClientRect();
    return { x: rect.left + (v.x + 1) / 2 * rect.width, y: rect.top + (1 - v.y) / 2 * rect.height };
  }

  function setPanel(i) {
    stopAnimation();
    state.playing = null;
    state.panel = i;
    body.dataset.panel = String(i);
    var panel = data.panels[i];
    document.querySelectorAll('#tabs button').forEach(function (b, k) {
      b.className = k === i ? 'active' : '';
    });
    document.getElementById('title').textContent = panel.title;
    document.getElementById('sub').textContent = panel.subtitle;
    var verdict = document.getElementById('verdict');
    verdict.className = panel.verdict;
    verdict.textContent = panel.verdict ? 'replay: ' + panel.verdict + (panel.reason ? ' (' + panel.reason + ')' : '') : '';
    var legend = document.getElementById('legend');
    legend.innerHTML = '';
    var head = document.createElement('div');
    head.textContent = 'colour: ' + panel.colour_by;
    legend.appendChild(head);
    panel.legend.forEach(function (e) {
      var row = document.createElement('div'), sw = document.createElement('span'), t = document.createElement('span');
      row.className = 'legend-entry'; sw.className = 'swatch'; sw.style.background = e.colour;
      t.textContent = e.label + (e.count ? ' (' + e.count + ')' : '') + (e.detail ? ' ' + e.detail : '');
      row.appendChild(sw); row.appendChild(t); legend.appendChild(row);
    });
    var step = document.getElementById('step');
    step.max = panel.boxes.length;
    buildPanel(i);
    setStep(panel.boxes.length, false);
  }

  // ---- page controls
  var tabs = document.getElementById('tabs');
  if (data.panels.length > 1) {
    data.panels.forEach(function (p, i) {
      var b = document.createElement('button');
      b.textContent = (data.kind === 'truss' ? 'bin ' : 'pallet ') + (i + 1);
      b.addEventListener('click', function () { setPanel(i); });
      tabs.appendChild(b);
    });
  }
  document.getElementById('step').addEventListener('input', function (e) {
    var k = +e.target.value;
    state.playing = null;
    setStep(k, k === state.step + 1);
  });
  document.getElementById('play').addEventListener('click', play);
  var down = null;
  renderer.domElement.addEventListener('pointerdown', function (e) { down = { x: e.clientX, y: e.clientY }; });
  renderer.domElement.addEventListener('pointerup', function (e) {
    if (down && Math.abs(e.clientX - down.x) + Math.abs(e.clientY - down.y) < 5) select(pick(e.clientX, e.clientY));
    down = null;
  });
  window.addEventListener('resize', function () {
    renderer.setSize(container.clientWidth, container.clientHeight);
    camera.aspect = container.clientWidth / container.clientHeight;
    camera.updateProjectionMatrix();
    draw();
  });
  window.palletplan = {
    setPanel: setPanel, setStep: setStep, boxesDrawn: boxesDrawn, screenPoint: screenPoint,
    pick: pick, info: function () { return document.getElementById('info').textContent; }
  };

  try {
    setPanel(0);
  } catch (e) {
    fail('cannot draw the scene: ' + e.message);
    return;
  }
  body.dataset.panels = String(data.panels.length);
  body.dataset.readyMs = String(Math.round(performance.now()));  // since navigation start
  body.dataset.ready = '1';
})();
