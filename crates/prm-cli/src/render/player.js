// prm animation player: reads the JSON in #prm-data and animates the robot along the timed
// path. No network access, no libraries. The page reports its state on <body> as
// data-prm-ready, data-prm-frames, data-prm-time and data-prm-error (used by the smoke test).
(function () {
  'use strict';
  var body = document.body;
  window.addEventListener('error', function (e) {
    body.setAttribute('data-prm-error', String(e.message || e));
  });
  var NS = 'http://www.w3.org/2000/svg';
  var data = JSON.parse(document.getElementById('prm-data').textContent);

  function el(name, attrs, parent) {
    var node = document.createElementNS(NS, name);
    for (var k in attrs) {
      if (Object.prototype.hasOwnProperty.call(attrs, k)) node.setAttribute(k, attrs[k]);
    }
    if (parent) parent.appendChild(node);
    return node;
  }

  // ---- kinematics -------------------------------------------------------------------------
  var robot = data.robot;
  // Planar arm: the absolute angle of link i is the sum of joint angles 0..=i, from the base.
  function armPoints(q) {
    var pts = [[robot.base[0], robot.base[1]]];
    var x = robot.base[0], y = robot.base[1], a = 0;
    for (var i = 0; i < robot.link_lengths.length; i++) {
      a += q[i] || 0;
      x += robot.link_lengths[i] * Math.cos(a);
      y += robot.link_lengths[i] * Math.sin(a);
      pts.push([x, y]);
    }
    return pts;
  }
  function tip(q) {
    if (robot.kind === 'arm') {
      var p = armPoints(q);
      return p[p.length - 1];
    }
    return [q[0] || 0, q[1] || 0];
  }

  // ---- timing -----------------------------------------------------------------------------
  var times = data.times, configs = data.configs;
  var t0 = times.length ? times[0] : 0;
  var t1 = times.length ? times[times.length - 1] : 0;
  function configAt(t) {
    var n = times.length;
    if (n === 0) return null;
    if (t <= times[0]) return configs[0];
    if (t >= times[n - 1]) return configs[n - 1];
    var lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    var span = times[hi] - times[lo];
    var s = span > 0 ? (t - times[lo]) / span : 1;
    var a = configs[lo], b = configs[hi], out = [];
    for (var i = 0; i < a.length; i++) out.push(a[i] + s * (b[i] - a[i]));
    return out;
  }

  // ---- scene ------------------------------------------------------------------------------
  var bx0 = data.bounds[0][0], by0 = data.bounds[0][1];
  var bx1 = data.bounds[1][0], by1 = data.bounds[1][1];
  var ext = Math.max(bx1 - bx0, by1 - by0) || 1;
  var pad = 0.04 * ext, u = ext / 100;
  var svg = document.getElementById('scene');
  svg.setAttribute('viewBox', [bx0 - pad, -(by1 + pad), bx1 - bx0 + 2 * pad, by1 - by0 + 2 * pad].join(' '));
  // World coordinates, y up.
  var world = el('g', { transform: 'scale(1,-1)' }, svg);
  el('rect', { 'class': 'bounds', x: bx0, y: by0, width: bx1 - bx0, height: by1 - by0 }, world);
  data.obstacles.forEach(function (o) {
    if (o.kind === 'box') {
      el('rect', { 'class': 'obstacle', x: o.min[0], y: o.min[1], width: o.max[0] - o.min[0], height: o.max[1] - o.min[1] }, world);
    } else if (o.kind === 'circle') {
      el('circle', { 'class': 'obstacle', cx: o.center[0], cy: o.center[1], r: o.radius }, world);
    } else if (o.kind === 'polygon') {
      el('polygon', { 'class': 'obstacle', points: o.points.map(function (p) { return p.join(','); }).join(' ') }, world);
    }
  });
  var trace = data.path.length ? data.path : configs.map(tip);
  if (trace.length > 1) {
    el('polyline', { 'class': 'trace', points: trace.map(function (p) { return p.join(','); }).join(' ') }, world);
  }
  var done = el('polyline', { 'class': 'trace-done', points: '' }, world);
  function marker(p, cls) {
    if (!p) return;
    if (cls === 'start') {
      el('circle', { 'class': 'start', cx: p[0], cy: p[1], r: 1.3 * u }, world);
    } else {
      var r = 1.5 * u;
      el('polygon', { 'class': 'goal', points: [[p[0], p[1] + r], [p[0] + r, p[1]], [p[0], p[1] - r], [p[0] - r, p[1]]].map(function (q) { return q.join(','); }).join(' ') }, world);
    }
  }
  marker(data.start, 'start');
  marker(data.goal, 'goal');

  var rob = el('g', { 'class': 'robot', id: 'robot' }, world);
  var links = [], joints = [], disc = null;
  if (robot.kind === 'arm') {
    var lw = robot.link_radius > 0 ? 2 * robot.link_radius : 0.8 * u;
    for (var i = 0; i < robot.link_lengths.length; i++) {
      links.push(el('line', { 'class': 'link', 'stroke-width': lw }, rob));
    }
    var jr = Math.max(0.45 * lw, 0.6 * u);
    for (var j = 0; j <= robot.link_lengths.length; j++) {
      joints.push(el('circle', { 'class': j === 0 ? 'joint base' : 'joint', r: j === 0 ? 1.4 * jr : jr }, rob));
    }
  } else {
    disc = el('circle', { 'class': 'disc', r: robot.radius > 0 ? robot.radius : 1.2 * u }, rob);
  }

  // ---- trajectory cursor --------------------------------------------------------------------
  var cursors = [];
  var plot = document.querySelector('#traj svg');
  if (plot && data.cursor) {
    data.cursor.panels.forEach(function (p) {
      cursors.push({ line: el('line', { 'class': 'cursor', y1: p[1], y2: p[3] }, plot), p: p });
    });
  }

  // ---- controls ---------------------------------------------------------------------------
  var slider = document.getElementById('time');
  var label = document.getElementById('time-label');
  var button = document.getElementById('play');
  var speedSel = document.getElementById('speed');
  slider.min = t0;
  slider.max = t1;
  slider.step = (t1 - t0) / 1000 || 0.001;
  slider.disabled = times.length < 2;
  button.disabled = times.length < 2;

  var t = t0, playing = false, loop = false, last = null, frames = 0;

  function fmt(v) { return (Math.round(v * 100) / 100).toFixed(2); }

  function show(time) {
    t = Math.min(Math.max(time, t0), t1);
    var q = configAt(t);
    if (q) {
      if (robot.kind === 'arm') {
        var pts = armPoints(q);
        links.forEach(function (l, i) {
          l.setAttribute('x1', pts[i][0]); l.setAttribute('y1', pts[i][1]);
          l.setAttribute('x2', pts[i + 1][0]); l.setAttribute('y2', pts[i + 1][1]);
        });
        joints.forEach(function (c, i) { c.setAttribute('cx', pts[i][0]); c.setAttribute('cy', pts[i][1]); });
      } else {
        disc.setAttribute('cx', q[0]); disc.setAttribute('cy', q[1]);
      }
      var passed = [];
      for (var k = 0; k < times.length && times[k] <= t; k++) passed.push(tip(configs[k]));
      passed.push(tip(q));
      done.setAttribute('points', passed.map(function (p) { return p.join(','); }).join(' '));
    }
    if (data.cursor) {
      var c = data.cursor, span = c.t1 - c.t0;
      cursors.forEach(function (cur) {
        var x = cur.p[0] + (span > 0 ? (t - c.t0) / span : 0) * (cur.p[2] - cur.p[0]);
        cur.line.setAttribute('x1', x); cur.line.setAttribute('x2', x);
      });
    }
    slider.value = t;
    label.textContent = 't = ' + fmt(t) + ' s / ' + fmt(t1) + ' s';
    body.setAttribute('data-prm-time', t.toFixed(3));
  }

  // Frames come from requestAnimationFrame, with a timer as a fallback for pages that get
  // few animation frames (hidden tabs, headless browsers with virtual time).
  var scheduled = false;
  function schedule() {
    if (scheduled) return;
    scheduled = true;
    var fired = false;
    function once() {
      if (fired) return;
      fired = true;
      scheduled = false;
      frame(window.performance.now());
    }
    window.requestAnimationFrame(once);
    window.setTimeout(once, 40);
  }

  function frame(now) {
    frames++;
    body.setAttribute('data-prm-frames', String(frames));
    if (playing) {
      if (last !== null) {
        var next = t + (now - last) / 1000 * Number(speedSel.value || 1);
        if (next >= t1) {
          if (loop) next = t0 + (next - t1) % Math.max(t1 - t0, 1e-9);
          else { next = t1; setPlaying(false); }
        }
        show(next);
      }
      last = now;
    }
    schedule();
  }

  function setPlaying(on) {
    playing = on && times.length > 1;
    last = null;
    button.textContent = playing ? 'Pause' : 'Play';
    button.setAttribute('aria-pressed', playing ? 'true' : 'false');
  }

  button.addEventListener('click', function () {
    if (!playing && t >= t1) show(t0);
    setPlaying(!playing);
  });
  slider.addEventListener('input', function () { setPlaying(false); show(Number(slider.value)); });
  document.addEventListener('keydown', function (e) {
    if (e.key === ' ' && e.target === body) { e.preventDefault(); button.click(); }
  });

  show(t0);
  if (window.location.hash === '#autoplay') { loop = true; setPlaying(true); }
  body.setAttribute('data-prm-ready', '1');
  schedule();
})();
