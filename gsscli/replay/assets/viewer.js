/* gsscli replay viewer: draws a match log's replay document (gsscli/replay/encode.py)
 * on a canvas, to scale, with the decision behind every kick. No dependencies, no
 * network. World frame: metres, x along the field (goals at x = ±L/2), y to the left;
 * the canvas draws it with y up. */
(function () {
  'use strict';

  var errors = [];
  window.addEventListener('error', function (e) {
    errors.push(String(e.message || e.error || e));
  });

  var doc = JSON.parse(document.getElementById('replay-data').textContent);
  var H = doc.header;
  var F = H.field;
  var TEAMS = H.teams;
  var N_ROBOTS = H.robot_radius_m.length;
  var PER_TEAM = N_ROBOTS / 2;
  var DURATION = doc.duration_s;
  var EVENTS = doc.events;

  // ---- the timeline: undo the delta coding ---------------------------------------
  function undelta(a) {
    var out = new Float64Array(a.length), s = 0;
    for (var i = 0; i < a.length; i++) { s += a[i]; out[i] = s; }
    return out;
  }
  var TL = doc.timeline;
  var N = TL.n;
  var T = undelta(TL.t_ms);               // ms
  var BX = undelta(TL.ball_x), BY = undelta(TL.ball_y);   // mm
  var RX = TL.x.map(undelta), RY = TL.y.map(undelta), RTH = TL.th.map(undelta); // mm, mrad
  var HOLDER = TL.holder, OFF = TL.off;
  var JUMP = new Uint8Array(N);           // states that a jump (replacement, kick-off) starts
  EVENTS.forEach(function (ev) { if (ev.jump && ev.i >= 0) JUMP[ev.i] = 1; });

  var GOALS = EVENTS.filter(function (ev) { return ev.type === 'goal'; });
  var KICKS = [];
  EVENTS.forEach(function (ev, k) { if (ev.type === 'kick') KICKS.push(k); });

  // ---- colours ---------------------------------------------------------------------
  var NAMED = { red: '#d62728', blue: '#1f5fbf', green: '#2ca02c', orange: '#ff7f0e',
    purple: '#9467bd', yellow: '#e6c619', black: '#222222', white: '#f4f4f4',
    cyan: '#17becf', pink: '#e377c2', grey: '#7f7f7f', gray: '#7f7f7f' };
  var probe = document.createElement('canvas').getContext('2d');
  function cssColour(c, fallback) {
    var key = String(c || '').trim().toLowerCase();
    if (NAMED[key]) return NAMED[key];
    probe.fillStyle = '#010203';
    probe.fillStyle = key;
    return probe.fillStyle === '#010203' ? fallback : probe.fillStyle;
  }
  var TEAM_COLOUR = [cssColour(TEAMS[0].colour, '#d62728'), cssColour(TEAMS[1].colour, '#1f5fbf')];
  var CARPET = '#6b8f6b';
  // viridis, as matplotlib draws the decision map (gsscli/plotting.py)
  var VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
    [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
  function viridis(u) {
    u = Math.max(0, Math.min(1, u)) * (VIRIDIS.length - 1);
    var i = Math.min(Math.floor(u), VIRIDIS.length - 2), f = u - i;
    var a = VIRIDIS[i], b = VIRIDIS[i + 1];
    return 'rgb(' + Math.round(a[0] + f * (b[0] - a[0])) + ',' +
      Math.round(a[1] + f * (b[1] - a[1])) + ',' + Math.round(a[2] + f * (b[2] - a[2])) + ')';
  }
  var VIRIDIS_CSS = 'linear-gradient(to right,' + VIRIDIS.map(function (c, i) {
    return 'rgb(' + c.join(',') + ') ' + (100 * i / (VIRIDIS.length - 1)).toFixed(1) + '%';
  }).join(',') + ')';

  // ---- formatting ------------------------------------------------------------------
  function clock(t, tenths) {
    var m = Math.floor(t / 60), s = t - 60 * m;
    var ss = tenths ? s.toFixed(1) : String(Math.floor(s));
    if (s < 10) ss = '0' + ss;
    return m + ':' + ss;
  }
  function num(x, d) { return (x === null || x === undefined || isNaN(x)) ? '—' : x.toFixed(d); }
  function signed(x, d) { return (x >= 0 ? '+' : '') + num(x, d); }
  function pt(p) { return p ? '(' + num(p[0], 2) + ', ' + num(p[1], 2) + ')' : '—'; }
  function who(r) {
    var k = Math.min(Math.floor(r / PER_TEAM), 1);
    return TEAMS[k].name + ' #' + (r - k * PER_TEAM);
  }
  function esc(s) {
    return String(s).replace(/[&<>"]/g, function (c) {
      return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c];
    });
  }
  function el(id) { return document.getElementById(id); }

  // ---- the player's state ----------------------------------------------------------
  var st = {
    time: 0,          // s, match clock
    idx: 0,           // timeline state shown
    playing: false,
    speed: 1,
    event: null,      // index into EVENTS the cursor sits on (after a jump or a step)
    lastWall: null
  };

  function idxAt(t) {  // last state with T <= t
    var ms = t * 1000 + 1e-6, lo = 0, hi = N - 1;
    if (T[0] > ms) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (T[mid] <= ms) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // ---- canvas and the world → pixel transform --------------------------------------
  var canvas = el('field'), ctx = canvas.getContext('2d');
  var HL = F.length_m / 2, HW = F.width_m / 2;
  var XMAX = HL + Math.max(F.border_end_m, F.goal_depth_m) + 0.08;
  var YMAX = HW + F.border_side_m + 0.08;
  (function () {  // also show whatever the match put beside the carpet (removed robots)
    var rmax = Math.max.apply(null, H.robot_radius_m) + 0.05;
    for (var r = 0; r < N_ROBOTS; r++) {
      for (var i = 0; i < N; i++) {
        XMAX = Math.max(XMAX, Math.min(Math.abs(RX[r][i]) / 1000 + rmax, 2 * HL));
        YMAX = Math.max(YMAX, Math.min(Math.abs(RY[r][i]) / 1000 + rmax, 2 * HW));
      }
    }
  })();
  var view = { scale: 100, ox: 0, oy: 0, dpr: 1 };

  function resize() {
    var wrap = el('canvas-wrap');
    var w = Math.max(wrap.clientWidth, 200);
    var top = wrap.getBoundingClientRect().top;
    var below = el('controls').offsetHeight + el('help').offsetHeight + 40;
    var h = Math.max(window.innerHeight - top - below, 200);
    var scale = Math.min(w / (2 * XMAX), h / (2 * YMAX));
    var cw = Math.floor(2 * XMAX * scale), ch = Math.floor(2 * YMAX * scale);
    var dpr = window.devicePixelRatio || 1;
    canvas.style.width = cw + 'px';
    canvas.style.height = ch + 'px';
    canvas.width = Math.round(cw * dpr);
    canvas.height = Math.round(ch * dpr);
    view = { scale: scale, ox: cw / 2, oy: ch / 2, dpr: dpr };
    draw();
  }
  function world() {  // draw in metres, y up
    var s = view.scale * view.dpr;
    ctx.setTransform(s, 0, 0, -s, view.ox * view.dpr, view.oy * view.dpr);
  }
  function px(n) { return n / view.scale; }  // n CSS pixels in metres
  function toPx(x, y) { return [view.ox + x * view.scale, view.oy - y * view.scale]; }
  function toWorld(cx, cy) { return [(cx - view.ox) / view.scale, (view.oy - cy) / view.scale]; }

  function text(s, x, y, opts) {  // text at a world point, drawn in screen pixels
    var p = toPx(x, y);
    ctx.save();
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    ctx.font = (opts.bold ? 'bold ' : '') + (opts.size || 11) + 'px system-ui, sans-serif';
    ctx.textAlign = opts.align || 'center';
    ctx.textBaseline = opts.baseline || 'middle';
    if (opts.halo) {
      ctx.lineWidth = 3; ctx.strokeStyle = opts.halo; ctx.lineJoin = 'round';
      ctx.strokeText(s, p[0] + (opts.dx || 0), p[1] + (opts.dy || 0));
    }
    ctx.fillStyle = opts.colour || '#fff';
    ctx.fillText(s, p[0] + (opts.dx || 0), p[1] + (opts.dy || 0));
    ctx.restore();
  }

  // ---- the field (as gsscli.plotting.draw_field draws it) --------------------------
  function drawField() {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#5b7a5b';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    world();
    var be = F.border_end_m, bs = F.border_side_m;
    ctx.fillStyle = CARPET;
    ctx.fillRect(-HL - be, -HW - bs, F.length_m + 2 * be, F.width_m + 2 * bs);
    drawLines();
  }
  function drawLines() {  // lines, goals, posts and labels: also redrawn over a map
    world();
    var be = F.border_end_m, bs = F.border_side_m;
    ctx.strokeStyle = '#fff';
    ctx.lineWidth = px(2);
    ctx.strokeRect(-HL, -HW, F.length_m, F.width_m);
    ctx.beginPath(); ctx.moveTo(0, -HW); ctx.lineTo(0, HW); ctx.stroke();
    ctx.beginPath(); ctx.arc(0, 0, F.centre_circle_diameter_m / 2, 0, 2 * Math.PI); ctx.stroke();
    var pw = F.penalty_area_width_m, pd = F.penalty_area_depth_m;
    ctx.strokeRect(HL - pd, -pw / 2, pd, pw);
    ctx.strokeRect(-HL, -pw / 2, pd, pw);
    var hg = F.goal_width_m / 2, gd = F.goal_depth_m;
    ctx.fillStyle = 'rgba(255,213,79,0.92)';   // +x goal yellow, −x goal sky blue
    ctx.fillRect(HL, -hg, gd, 2 * hg);
    ctx.fillStyle = 'rgba(144,202,249,0.92)';
    ctx.fillRect(-HL - gd, -hg, gd, 2 * hg);
    ctx.fillStyle = '#fff';
    var pr = Math.max(H.post_radius_m || 0.02, px(1.5));
    [[HL, hg], [HL, -hg], [-HL, hg], [-HL, -hg]].forEach(function (p) {
      ctx.beginPath(); ctx.arc(p[0], p[1], pr, 0, 2 * Math.PI); ctx.fill();
    });
    // throw-in lines (where an out ball is replaced)
    var yt = HW - F.throw_in_inset_m, xt = HL - F.throw_in_end_margin_m;
    ctx.save();
    ctx.globalAlpha = 0.5; ctx.lineWidth = px(1); ctx.setLineDash([px(5), px(5)]);
    [-1, 1].forEach(function (sy) {
      ctx.beginPath(); ctx.moveTo(-xt, sy * yt); ctx.lineTo(xt, sy * yt); ctx.stroke();
    });
    ctx.restore();
    // scale bar: 1 m
    var x0 = -HL - be + 0.08, y0 = -HW - bs + 0.06;
    ctx.lineWidth = px(2); ctx.strokeStyle = '#fff';
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x0 + 1, y0);
    ctx.moveTo(x0, y0 - px(3)); ctx.lineTo(x0, y0 + px(3));
    ctx.moveTo(x0 + 1, y0 - px(3)); ctx.lineTo(x0 + 1, y0 + px(3)); ctx.stroke();
    text('1 m', x0 + 0.5, y0, { dy: -9, size: 11 });
    var half = currentHalf();
    if (half) {
      var plus = half.attacks_plus;
      text(TEAMS[plus].name + ' attacks →', HL - 0.05, HW + bs / 2,
        { align: 'right', size: 12, bold: true, colour: TEAM_COLOUR[plus], halo: '#fff' });
      text('← ' + TEAMS[1 - plus].name + ' attacks', -HL + 0.05, HW + bs / 2,
        { align: 'left', size: 12, bold: true, colour: TEAM_COLOUR[1 - plus], halo: '#fff' });
    }
  }

  // ---- robots and ball -------------------------------------------------------------
  function lerpAngle(a, b, f) {
    var d = b - a;
    while (d > Math.PI) d -= 2 * Math.PI;
    while (d < -Math.PI) d += 2 * Math.PI;
    return a + f * d;
  }
  function pose() {  // the state to draw: interpolated while playing between two states
    var i = st.idx, j = i + 1, f = 0;
    if (st.playing && j < N && !JUMP[j] && T[j] > T[i]) {
      f = Math.max(0, Math.min(1, (st.time * 1000 - T[i]) / (T[j] - T[i])));
      if (Math.hypot(BX[j] - BX[i], BY[j] - BY[i]) > 600) f = 0;
    }
    var p = { ball: [(BX[i] + f * (BX[j] - BX[i])) / 1000, (BY[i] + f * (BY[j] - BY[i])) / 1000],
      robots: [], holder: HOLDER[i], off: OFF[i] };
    for (var r = 0; r < N_ROBOTS; r++) {
      var x = RX[r][i], y = RY[r][i], th = RTH[r][i] / 1000;
      if (f > 0 && Math.hypot(RX[r][j] - x, RY[r][j] - y) < 600) {
        x += f * (RX[r][j] - x); y += f * (RY[r][j] - y);
        th = lerpAngle(th, RTH[r][j] / 1000, f);
      }
      p.robots.push([x / 1000, y / 1000, th]);
    }
    return p;
  }
  function drawRobots(p) {
    for (var r = 0; r < N_ROBOTS; r++) {
      var k = Math.min(Math.floor(r / PER_TEAM), 1);
      var x = p.robots[r][0], y = p.robots[r][1], th = p.robots[r][2];
      var rad = H.robot_radius_m[r], off = (p.off >> r) & 1;
      ctx.save();
      if (off) { ctx.globalAlpha = 0.35; ctx.setLineDash([px(3), px(2)]); }
      ctx.beginPath(); ctx.arc(x, y, rad, 0, 2 * Math.PI);
      ctx.fillStyle = TEAM_COLOUR[k]; ctx.fill();
      ctx.lineWidth = px(1.2); ctx.strokeStyle = '#000'; ctx.stroke();
      if (p.holder === r) {
        ctx.beginPath(); ctx.arc(x, y, rad + px(3), 0, 2 * Math.PI);
        ctx.lineWidth = px(2); ctx.strokeStyle = '#fff'; ctx.stroke();
      }
      ctx.setLineDash([]);
      ctx.beginPath(); ctx.moveTo(x, y);
      ctx.lineTo(x + 1.6 * rad * Math.cos(th), y + 1.6 * rad * Math.sin(th));
      ctx.lineWidth = px(2.5); ctx.strokeStyle = '#000'; ctx.stroke();
      ctx.restore();
      text(String(r - k * PER_TEAM), x, y, { bold: true, size: Math.max(9, Math.min(13,
        rad * view.scale * 0.8)), colour: '#fff', halo: off ? null : 'rgba(0,0,0,0.35)' });
      if (off) text('off', x, y + rad, { size: 10, dy: -8, colour: '#fff', halo: '#333' });
    }
  }
  function drawBall(xy) {
    ctx.beginPath();
    ctx.arc(xy[0], xy[1], Math.max(F.ball_radius_m, 0.04), 0, 2 * Math.PI);
    ctx.fillStyle = '#ff8c00'; ctx.fill();
    ctx.lineWidth = px(1.2); ctx.strokeStyle = '#000'; ctx.stroke();
  }

  // ---- markers ---------------------------------------------------------------------
  function ring(xy, rpx, colour, lw) {
    ctx.beginPath(); ctx.arc(xy[0], xy[1], px(rpx), 0, 2 * Math.PI);
    ctx.lineWidth = px(lw); ctx.strokeStyle = colour; ctx.stroke();
  }
  function arrow(a, b, colour, lw, dash) {
    var dx = b[0] - a[0], dy = b[1] - a[1], d = Math.hypot(dx, dy);
    if (d < 1e-6) return;
    var ux = dx / d, uy = dy / d, head = px(10);
    ctx.save();
    ctx.strokeStyle = colour; ctx.fillStyle = colour; ctx.lineWidth = px(lw);
    if (dash) ctx.setLineDash(dash.map(px));
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0] - ux * head, b[1] - uy * head);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.beginPath(); ctx.moveTo(b[0], b[1]);
    ctx.lineTo(b[0] - ux * head - uy * head * 0.45, b[1] - uy * head + ux * head * 0.45);
    ctx.lineTo(b[0] - ux * head + uy * head * 0.45, b[1] - uy * head - ux * head * 0.45);
    ctx.closePath(); ctx.fill();
    ctx.restore();
  }
  function cross(xy, rpx, colour) {
    var r = px(rpx);
    ctx.save();
    ctx.lineCap = 'round';
    [['#000', 5], [colour, 2.5]].forEach(function (s) {
      ctx.strokeStyle = s[0]; ctx.lineWidth = px(s[1]);
      ctx.beginPath();
      ctx.moveTo(xy[0] - r, xy[1] - r); ctx.lineTo(xy[0] + r, xy[1] + r);
      ctx.moveTo(xy[0] - r, xy[1] + r); ctx.lineTo(xy[0] + r, xy[1] - r);
      ctx.stroke();
    });
    ctx.restore();
  }

  // ---- the decision overlay --------------------------------------------------------
  // A kick's decision is its strategy's replay view (gsscli/replay/decisions.py):
  // layers of values (polar cells, points), the chosen point, facts, a table, notes.
  function isView(d) { return !!d && !d.unreadable && Array.isArray(d.layers); }
  function viewRange(d) {  // the colour scale: the view's own, or its values' range
    var given = d.legend && d.legend.range;
    if (given) return { lo: given[0], hi: given[1], given: true };
    var lo = Infinity, hi = -Infinity, n = 0;
    d.layers.forEach(function (layer) {
      layer.values.forEach(function (v) {
        if (v === null) return;
        n++; if (v < lo) lo = v; if (v > hi) hi = v;
      });
    });
    if (!n) { lo = -1000; hi = 1000; }
    if (hi - lo < 1) { lo -= 1; hi += 1; }
    return { lo: lo / 1000, hi: hi / 1000, given: false };
  }
  function colourOf(v, rg) { return viridis((v / 1000 - rg.lo) / (rg.hi - rg.lo)); }
  function cellEdges(values, k) {  // edges of cell k from the midpoints between values
    var n = values.length, v = values[k];
    var step = n > 1 ? (k + 1 < n ? values[k + 1] - v : v - values[k - 1]) : v;
    var prev = n > 1 ? (k > 0 ? v - values[k - 1] : values[k + 1] - v) : v;
    return [v - prev / 2, v + step / 2];
  }
  function drawPolar(layer, rg) {
    var nr = layer.radii_mm.length, nh = layer.headings_mrad.length;
    var radii = layer.radii_mm.map(function (r) { return r / 1000; });
    var heads = layer.headings_mrad.map(function (h) { return h / 1000; });
    var cx = layer.centre[0], cy = layer.centre[1];
    ctx.save();
    for (var a = 0; a < nr; a++) {
      var re = cellEdges(radii, a), r0 = Math.max(0, re[0]), r1 = re[1];
      for (var b = 0; b < nh; b++) {
        var he = nh > 1 ? cellEdges(heads, b) : [0, 2 * Math.PI];
        var v = layer.values[a * nh + b];
        ctx.beginPath();
        ctx.arc(cx, cy, r1, he[0], he[1], false);
        ctx.arc(cx, cy, r0, he[1], he[0], true);
        ctx.closePath();
        if (v === null) {
          ctx.globalAlpha = 0.35; ctx.fillStyle = '#444';
        } else {
          ctx.globalAlpha = 0.78; ctx.fillStyle = colourOf(v, rg);
        }
        ctx.fill();
      }
    }
    ctx.restore();
  }
  function drawPoints(layer, rg) {
    var P = layer.values;
    var order = P.map(function (v, q) { return q; });
    order.sort(function (a, b) {  // the largest on top; points without a value below
      return (P[a] === null ? -Infinity : P[a]) - (P[b] === null ? -Infinity : P[b]);
    });
    order.forEach(function (q) {
      ctx.beginPath(); ctx.arc(layer.x_mm[q] / 1000, layer.y_mm[q] / 1000, px(5), 0, 2 * Math.PI);
      ctx.fillStyle = P[q] === null ? '#444' : colourOf(P[q], rg); ctx.fill();
      ctx.lineWidth = px(0.8); ctx.strokeStyle = '#000'; ctx.stroke();
    });
  }
  function drawView(d, ev) {
    var rg = viewRange(d);
    d.layers.forEach(function (layer) {
      if (layer.kind === 'polar') drawPolar(layer, rg);
      else if (layer.kind === 'points') drawPoints(layer, rg);
    });
    return { range: rg, chosen: d.chosen || ev.target, value: d.value };
  }
  function kickParams(ev) {
    var table = (H.kick_tables || {})[TEAMS[ev.team].name] || [];
    for (var q = 0; q < table.length; q++) if (table[q].name === ev.kick) return table[q];
    return null;
  }
  function drawSpread(ev) {  // the kick's μ ± σ region around the ball (Fig. 1a)
    var kp = kickParams(ev);
    if (!kp) return;
    var th = RTH[ev.robot][ev.i] / 1000 + kp.mu_theta_deg * Math.PI / 180;
    var sth = kp.sigma_theta_deg * Math.PI / 180;
    var r0 = Math.max(0, kp.mu_r - kp.sigma_r), r1 = kp.mu_r + kp.sigma_r;
    ctx.save();
    ctx.beginPath();
    ctx.arc(ev.from[0], ev.from[1], r1, th - sth, th + sth, false);
    ctx.arc(ev.from[0], ev.from[1], r0, th + sth, th - sth, true);
    ctx.closePath();
    ctx.fillStyle = 'rgba(255,255,255,0.12)'; ctx.fill();
    ctx.setLineDash([px(5), px(3)]); ctx.lineWidth = px(1.8); ctx.strokeStyle = '#fff';
    ctx.stroke();
    ctx.restore();
  }
  function drawKick(ev, full) {  // the map (or, while playing, a faint target line)
    var d = ev.decision, res = null;
    world();
    if (full && isView(d)) res = drawView(d, ev);
    if (!full && ev.target) {
      arrow(ev.from, ev.target, 'rgba(255,255,255,0.6)', 1.2, [4, 4]);
      ring(ev.target, 6, 'rgba(255,255,255,0.8)', 1.5);
    }
    return res;
  }
  function drawKickMarks(ev, res) {  // over the map: spread, dribble, choice, outcome
    var d = ev.decision;
    var chosen = (res && res.chosen) || ev.target;
    var from = (d && d.ball) || ev.from;
    world();
    drawSpread(ev);
    if (d && d.ball && Math.hypot(d.ball[0] - ev.from[0], d.ball[1] - ev.from[1]) > 0.02) {
      arrow(d.ball, ev.from, '#fff', 1.5, [3, 3]);   // the dribble to the kicking spot
    }
    arrow(ev.from, ev.end, '#ff8c00', 2, [6, 4]);
    cross(ev.end, 6, '#ff8c00');
    if (chosen) {
      arrow(from, chosen, '#ff2a2a', 2, null);
      ring(chosen, 9, '#ff2a2a', 3);
      text(res ? 'chosen' : 'target', chosen[0], chosen[1], { dy: -18, size: 11, bold: true,
        colour: '#ff2a2a', halo: '#fff' });
    }
    text('outcome', ev.end[0], ev.end[1], { dy: 16, size: 11, bold: true, colour: '#ff8c00',
      halo: '#222' });
  }

  // ---- which kick to explain -------------------------------------------------------
  function activeKick() {  // index into EVENTS, or null
    if (st.event !== null) return EVENTS[st.event].type === 'kick' ? st.event : null;
    for (var q = KICKS.length - 1; q >= 0; q--) {
      var ev = EVENTS[KICKS[q]];
      if (ev.i > st.idx) continue;
      var endI = ev.outcome_i === undefined ? N : ev.outcome_i;
      return st.idx < endI ? KICKS[q] : null;
    }
    return null;
  }
  function currentHalf() {
    var h = null;
    for (var k = 0; k < doc.halves.length; k++) {
      if (doc.halves[k].t * 1000 <= T[st.idx] + 1e-6) h = doc.halves[k];
    }
    return h || doc.halves[0] || null;
  }
  function scoreAt(i) {
    var s = [0, 0];
    for (var k = 0; k < GOALS.length; k++) if (GOALS[k].i <= i) s = GOALS[k].score;
    return s;
  }

  // ---- drawing it all --------------------------------------------------------------
  var lastOverlay = null;
  function draw() {
    drawField();
    var k = activeKick(), full = k !== null && !st.playing, res = null;
    if (k !== null) res = drawKick(EVENTS[k], full);
    if (full) {
      ctx.save(); ctx.globalAlpha = 0.6; drawLines(); ctx.restore();
      drawKickMarks(EVENTS[k], res);
    }
    world();
    var p = pose();
    drawRobots(p);
    world();
    drawBall(p.ball);
    lastOverlay = full ? { k: k, res: res } : null;
    updateHud();
    updatePanel(full ? k : null, res);
  }

  function updateHud() {
    var s = scoreAt(st.idx);
    el('score').textContent = s[0] + ' – ' + s[1];
    el('clock').textContent = clock(st.time, true);
    var half = currentHalf();
    el('half').textContent = half ? (['1st', '2nd', '3rd', '4th'][half.half] || (half.half + 1) +
      'th') + ' half' : '';
    [0, 1].forEach(function (t) {
      var dir = half ? (half.attacks_plus === t ? '→' : '←') : '';
      el(t ? 'team-b' : 'team-a').querySelector('.dir').textContent = dir;
    });
    el('time').textContent = clock(st.time, true) + ' / ' + clock(DURATION, false);
    el('scrub').value = String(Math.round(st.time * 10));
    var play = el('play');
    play.classList.toggle('playing', st.playing);
    play.setAttribute('aria-label', st.playing ? 'pause' : 'play');
    markCurrent();
  }

  // ---- the decision panel ----------------------------------------------------------
  var panelKey = null;
  function updatePanel(k, res) {
    var key = k === null ? (st.playing ? 'playing' : 'idle') : 'k' + k;
    if (key === panelKey) return;
    panelKey = key;
    var body = el('decision-body'), legend = el('legend'), notes = el('decision-notes');
    legend.hidden = true;
    notes.innerHTML = '';
    if (k === null) {
      el('decision-title').textContent = 'Decision';
      body.innerHTML = '<p class="muted">' + (st.playing ?
        'Playing. Pause while a kicked ball rolls, or click a kick in the list, to see the ' +
        'decision map its robot evaluated.' :
        'Click a kick in the list (or pause while a kicked ball rolls) to see why it was ' +
        'chosen: the decision map the kicker\'s strategy evaluated, the point it chose and ' +
        'what became of the kick.') + '</p>' + summary();
      return;
    }
    var ev = EVENTS[k], d = ev.decision, team = TEAMS[ev.team];
    el('decision-title').innerHTML = 'Kick at ' + clock(ev.t, true) + ' — <span style="color:' +
      TEAM_COLOUR[ev.team] + '">' + esc(who(ev.robot)) + '</span>';
    var rows = [
      ['strategy', esc(team.strategy)],
      ['kick', esc(ev.kick)],
      ['from', pt(ev.from)],
      ['target', pt(ev.target)],
      ['stops at', pt(ev.end) + (ev.on_target ? ' — <b style="color:#b8860b">on target</b>' : '')],
      ['outcome', esc(ev.outcome || '—')]
    ];
    var html = '';
    if (isView(d) && res) {
      var rg = res.range;
      rows.splice.apply(rows, [4, 0].concat(d.facts.map(function (f) {
        return [esc(f[0]), esc(f[1])];
      })));
      html += d.notes.map(function (n) { return '<p class="muted">' + esc(n) + '</p>'; }).join('');
      if (d.table) html += viewTable(d.table);
      if (d.legend && d.legend.label) {
        var fmt = function (x) { return rg.given ? String(+x.toFixed(2)) : signed(x, 2); };
        legend.hidden = false;
        el('legend-bar').style.background = VIRIDIS_CSS;
        el('legend-min').textContent = fmt(rg.lo);
        el('legend-max').textContent = fmt(rg.hi);
        el('legend-label').textContent = d.legend.label;
        el('legend-mark').style.left = typeof res.value === 'number' ?
          (100 * (res.value - rg.lo) / (rg.hi - rg.lo)) + '%' : '-10px';
      }
    } else {
      html += '<p class="muted">' + (d ? (d.unreadable ? 'The decision data of this kick (' +
        esc(d.type) + ') could not be read: shown is its target.' : 'This strategy (' +
        esc(d.type) + ') logs no decision map: shown is its target.') :
        'No decision data for this kick (play the match with decisions recorded to see ' +
        'them). Shown is its target.') + '</p>';
    }
    body.innerHTML = '<div class="kv">' + rows.map(function (r) {
      return '<b>' + r[0] + '</b><span>' + r[1] + '</span>';
    }).join('') + '</div>';
    notes.innerHTML = html + '<p class="key"><span><i style="color:#ff2a2a">◯</i> chosen ' +
      'point</span><span><i>┅</i> the kick\'s μ ± σ region</span><span>' +
      '<i style="color:#ff8c00">✕</i> where it stopped</span></p>';
  }
  function viewTable(t) {
    var j = t.highlight;
    return '<table><tr>' + t.columns.map(function (c, q) {
      return '<th' + (q ? ' class="num"' : '') + '>' + esc(c) + '</th>';
    }).join('') + '</tr>' + t.rows.map(function (row, r) {
      return '<tr' + (r === j ? ' class="chosen"' : '') + '>' + row.map(function (c, q) {
        return '<td' + (q ? ' class="num"' : '') + '>' + esc(c) +
          (q === 0 && r === j ? ' ✔' : '') + '</td>';
      }).join('') + '</tr>';
    }).join('') + '</table>';
  }
  function summary() {
    var kicks = [0, 0], onTarget = [0, 0];
    KICKS.forEach(function (k) {
      var ev = EVENTS[k]; kicks[ev.team]++; if (ev.on_target) onTarget[ev.team]++;
    });
    return '<table><tr><th></th><th class="num">' + esc(TEAMS[0].name) + '</th><th class="num">' +
      esc(TEAMS[1].name) + '</th></tr>' +
      '<tr><td>strategy</td><td class="num">' + esc(TEAMS[0].strategy) + '</td><td class="num">' +
      esc(TEAMS[1].strategy) + '</td></tr>' +
      '<tr><td>kicks</td><td class="num">' + kicks[0] + '</td><td class="num">' + kicks[1] +
      '</td></tr><tr><td>shots on target</td><td class="num">' + onTarget[0] +
      '</td><td class="num">' + onTarget[1] + '</td></tr></table>';
  }

  // ---- the event list --------------------------------------------------------------
  var CATEGORY = { kick: 'kick', goal: 'goal', out: 'out', penalty: 'foul', hold: 'foul',
    'return': 'foul', kickoff: 'restart', half: 'restart', end: 'restart', take: 'take' };
  var list = el('events'), items = [];
  function buildList() {
    var frag = document.createDocumentFragment();
    EVENTS.forEach(function (ev, k) {
      var li = document.createElement('li');
      li.className = 'ev cat-' + (CATEGORY[ev.type] || 'restart') + ' type-' + ev.type;
      li.dataset.k = String(k);
      var colour = ev.team === null ? '#888' : TEAM_COLOUR[ev.team];
      var sub = '';
      if (ev.type === 'kick') {
        sub = '→ ' + pt(ev.target) + ' · ' + (ev.outcome || '') + (ev.on_target ? ' · on target' : '');
      }
      li.innerHTML = '<span class="t">' + clock(ev.t, false) + '</span><span class="dot" ' +
        'style="background:' + colour + '"></span><span class="what">' + esc(ev.text) +
        '</span>' + (sub ? '<span class="sub">' + esc(sub) + '</span>' : '');
      frag.appendChild(li);
      items.push(li);
    });
    list.appendChild(frag);
    list.addEventListener('click', function (e) {
      var li = e.target.closest ? e.target.closest('li') : null;
      if (li) jump(Number(li.dataset.k));
    });
  }
  function visible(k) {
    return !list.classList.contains('hide-' + (CATEGORY[EVENTS[k].type] || 'restart'));
  }
  var currentItem = null, selectedItem = null;
  function markCurrent() {
    var cur = null;
    if (st.event !== null) cur = st.event;
    else {
      for (var k = EVENTS.length - 1; k >= 0; k--) {
        if (EVENTS[k].i <= st.idx && visible(k)) { cur = k; break; }
      }
    }
    var item = cur === null ? null : items[cur];
    if (item !== currentItem) {
      if (currentItem) currentItem.classList.remove('current');
      if (item) item.classList.add('current');
      currentItem = item;
      if (item) keepInView(item);
    }
    var sel = st.event === null ? null : items[st.event];
    if (sel !== selectedItem) {
      if (selectedItem) selectedItem.classList.remove('selected');
      if (sel) sel.classList.add('selected');
      selectedItem = sel;
    }
  }
  function keepInView(item) {
    var top = item.offsetTop, bottom = top + item.offsetHeight;
    if (top < list.scrollTop || bottom > list.scrollTop + list.clientHeight) {
      list.scrollTop = Math.max(0, top - list.clientHeight / 3);
    }
  }

  // ---- controls --------------------------------------------------------------------
  function setTime(t) {
    st.time = Math.max(0, Math.min(DURATION, t));
    st.idx = idxAt(st.time);
  }
  function jump(k) {
    var ev = EVENTS[k];
    st.playing = false;
    st.event = k;
    st.idx = Math.max(0, Math.min(N - 1, ev.i));
    st.time = T[st.idx] / 1000;
    draw();
    keepInView(items[k]);
  }
  function step(dir) {  // to the previous or next visible event
    var k;
    if (dir > 0) {
      k = st.event !== null ? st.event + 1 : 0;
      if (st.event === null) while (k < EVENTS.length && EVENTS[k].i <= st.idx) k++;
      while (k < EVENTS.length && !visible(k)) k++;
      if (k < EVENTS.length) jump(k);
    } else {
      k = st.event !== null ? st.event - 1 : EVENTS.length - 1;
      if (st.event === null) while (k >= 0 && EVENTS[k].i >= st.idx) k--;
      while (k >= 0 && !visible(k)) k--;
      if (k >= 0) jump(k);
    }
  }
  function stepState(dir) {
    st.playing = false; st.event = null;
    st.idx = Math.max(0, Math.min(N - 1, st.idx + dir));
    st.time = T[st.idx] / 1000;
    draw();
  }
  function play() {
    if (st.time >= DURATION - 1e-9) setTime(0);
    st.playing = true;
    st.event = null;
    st.lastWall = null;
    panelKey = null;
    requestAnimationFrame(tick);
    draw();
  }
  function pause() {
    st.playing = false;
    panelKey = null;
    draw();
  }
  function tick(wall) {
    if (!st.playing) return;
    if (st.lastWall !== null) {
      var dt = Math.min((wall - st.lastWall) / 1000, 0.25) * st.speed;
      var t0 = st.time, t1 = Math.min(DURATION, t0 + dt);
      if (el('autopause').checked) {
        for (var q = 0; q < KICKS.length; q++) {
          var ev = EVENTS[KICKS[q]];
          if (ev.t > t0 && ev.t <= t1 && visible(KICKS[q])) { jump(KICKS[q]); return; }
        }
      }
      setTime(t1);
      if (st.time >= DURATION) { st.playing = false; }
    }
    st.lastWall = wall;
    draw();
    if (st.playing) requestAnimationFrame(tick);
  }

  function setupControls() {
    var a = el('team-a'), b = el('team-b');
    [a, b].forEach(function (node, t) {
      node.innerHTML = (t ? '<span class="dir"></span>' : '') +
        '<span class="chip" style="background:' + TEAM_COLOUR[t] + '"></span>' +
        esc(TEAMS[t].name) + ' <span class="strategy">' + esc(TEAMS[t].strategy) + '</span>' +
        (t ? '' : '<span class="dir"></span>');
    });
    var scrub = el('scrub');
    scrub.max = String(Math.round(DURATION * 10));
    scrub.addEventListener('input', function () {
      st.event = null;
      setTime(Number(scrub.value) / 10);
      draw();
    });
    el('play').addEventListener('click', function () { if (st.playing) pause(); else play(); });
    el('prev').addEventListener('click', function () { step(-1); });
    el('next').addEventListener('click', function () { step(1); });
    var speed = el('speed');
    speed.addEventListener('change', function () { st.speed = Number(speed.value); });
    st.speed = Number(speed.value);
    Array.prototype.forEach.call(document.querySelectorAll('#filters input'), function (box) {
      var apply = function () {
        list.classList.toggle('hide-' + box.dataset.cat, !box.checked);
        currentItem = null;
        markCurrent();
      };
      box.addEventListener('change', apply);
      apply();
    });
    document.addEventListener('keydown', function (e) {
      var tag = (e.target && e.target.tagName) || '';
      if (tag === 'INPUT' && e.target.type !== 'range' && e.target.type !== 'checkbox') return;
      if (tag === 'SELECT') return;
      if (tag === 'INPUT' && e.target.type === 'range' && e.key.indexOf('Arrow') === 0) return;
      if (e.key === ' ') { if (st.playing) pause(); else play(); e.preventDefault(); }
      else if (e.key === 'ArrowRight') { step(1); e.preventDefault(); }
      else if (e.key === 'ArrowLeft') { step(-1); e.preventDefault(); }
      else if (e.key === '.') stepState(1);
      else if (e.key === ',') stepState(-1);
      else if (e.key === 'Home') { st.event = null; setTime(0); draw(); }
      else if (e.key === 'End') { st.event = null; setTime(DURATION); draw(); }
    });
    canvas.addEventListener('mousemove', hover);
    canvas.addEventListener('mouseleave', function () { el('hover').hidden = true; });
    window.addEventListener('resize', resize);
  }

  // ---- hover: the value of the polar cell under the mouse ---------------------------
  function polarCell(layer, x, y) {  // flat index of the cell at (x, y), or −1
    var dx = x - layer.centre[0], dy = y - layer.centre[1], r = Math.hypot(dx, dy) * 1000;
    var radii = layer.radii_mm, nh = layer.headings_mrad.length, a = 0;
    for (var q = 1; q < radii.length; q++) {
      if (Math.abs(radii[q] - r) < Math.abs(radii[a] - r)) a = q;
    }
    var cellR = radii.length > 1 ? (radii[1] - radii[0]) : radii[0];
    if (Math.abs(radii[a] - r) > cellR * 0.75) return -1;
    var ang = Math.atan2(dy, dx), b = 0, bestD = Infinity;
    for (q = 0; q < nh; q++) {
      var dd = Math.abs(Math.atan2(Math.sin(ang - layer.headings_mrad[q] / 1000),
        Math.cos(ang - layer.headings_mrad[q] / 1000)));
      if (dd < bestD) { bestD = dd; b = q; }
    }
    return a * nh + b;
  }
  function hover(e) {
    var tip = el('hover');
    var o = lastOverlay, d = o && EVENTS[o.k].decision;
    var layer = isView(d) ? d.layers.filter(function (l) { return l.kind === 'polar'; })[0] : null;
    if (!layer) { tip.hidden = true; return; }
    var rect = canvas.getBoundingClientRect();
    var w = toWorld(e.clientX - rect.left, e.clientY - rect.top);
    var k = polarCell(layer, w[0], w[1]);
    if (k < 0) { tip.hidden = true; return; }
    var v = layer.values[k], nh = layer.headings_mrad.length;
    var chosen = d.chosen ? polarCell(layer, d.chosen[0], d.chosen[1]) : -1;
    tip.hidden = false;
    tip.textContent = (v === null ? (layer.missing || 'no value') :
      (layer.label || 'value') + ' = ' + signed(v / 1000, 3)) +
      '   r = ' + num(layer.radii_mm[Math.floor(k / nh)] / 1000, 2) + ' m' +
      (k === chosen ? '  (chosen)' : '');
    var wrap = el('canvas-wrap').getBoundingClientRect();
    tip.style.left = (e.clientX - wrap.left + 14) + 'px';
    tip.style.top = (e.clientY - wrap.top + 10) + 'px';
  }

  // ---- start -----------------------------------------------------------------------
  buildList();
  setupControls();
  setTime(0);
  resize();

  // For tests and the curious: the player's state, and a few handles.
  window.gssReplay = {
    state: function () {
      var o = lastOverlay;
      return { idx: st.idx, time: st.time, playing: st.playing, speed: st.speed,
        event: st.event, n: N, duration: DURATION, events: EVENTS.length,
        overlay: o ? o.k : null,
        overlayType: o ? ((EVENTS[o.k].decision || {}).type || 'none') : null,
        score: scoreAt(st.idx), errors: errors.slice() };
    },
    view: function () { return { scale: view.scale, ox: view.ox, oy: view.oy }; },
    jump: jump, play: play, pause: pause,
    seek: function (t) { st.event = null; setTime(t); draw(); },
    events: EVENTS
  };
})();
