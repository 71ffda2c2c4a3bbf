/* viewer.js - the match viewer of the tournament page, the league page and
 * `tow report`: why a match went the way it did.
 *
 * Five charts against time (excitation as the file defines it, activation,
 * fiber length over l0 with the range where the fiber can make active force
 * shaded, tendon force, block position in mm) and an animation of the block
 * between the supports with a zoom and a distance scale, because a 0.9 mm
 * match is invisible at the whole track's scale. Muscles are coloured by
 * activation, blue at 0 to red at 1, as SIMM shows them. Reads only the
 * embedded JSON; builds nodes with textContent, never innerHTML. */
var TowViewer = (function () {
  'use strict';
  var el = TowChart.el;
  var LEFT = '#1f5fbf', RIGHT = '#c0561b';

  function col(a) { a = Math.max(0, Math.min(1, a)); return 'rgb(' + Math.round(255 * a) + ',0,' + Math.round(255 * (1 - a)) + ')'; }

  /* The excitation as the muscle file defines it, clamped to [0, 1]: steps
   * are drawn as steps, the rest from the report's samples. */
  function excitationSeries(e, name, color, t1) {
    var x = e.exc ? e.exc.t.slice() : [0, t1], y = e.exc ? e.exc.u.map(function (u) { return Math.max(0, Math.min(1, u)); }) : [0, 0];
    if (!x.length) { x = [0, t1]; y = [0, 0]; }
    if (x[0] > 0) { x.unshift(0); y.unshift(y[0]); }
    if (x[x.length - 1] < t1) { x.push(t1); y.push(y[y.length - 1]); }
    var keep = x.map(function (v) { return v <= t1 + 1e-12; });
    return { name: name, x: x.filter(function (v, i) { return keep[i]; }), y: y.filter(function (v, i) { return keep[i]; }), color: color, step: !!(e.exc && e.exc.step), width: 2 };
  }

  /* The five charts of match m into container (the viewer, or a figure
   * of the lab-report draft); returns them, for the time cursor. */
  function matchCharts(charts, D, m, cursor, opts) {
    /* opts (optional): only: the chart numbers to draw (0 excitation, 1
     * activation, 2 fiber length, 3 tendon force, 4 block position), width
     * and height in px (class mode draws few charts and scales them up). */
    opts = opts || {};
    var drawn = [], n = -1;
    var L = D.entries[m.left], R = D.entries[m.right], t1 = m.t[m.t.length - 1];
    var w = opts.width || TowChart.layout(charts, 330), h = opts.height || 215;
    var ln = 'left: ' + L.id, rn = 'right: ' + R.id;
    function chart(spec) {
      n++;
      if (opts.only && opts.only.indexOf(n) < 0) return;
      spec.width = w; spec.height = h; spec.cursor = cursor; spec.xLabel = 't (s)'; spec.xTight = true;
      /* tow view: a side the file has no muscle for has no curves. */
      spec.series = spec.series.filter(function (s) { return !(s.name === ln && L.absent) && !(s.name === rn && R.absent); });
      drawn.push(TowChart.draw(charts, spec));
    }
    chart({ title: D.kind === 'view' ? 'Excitation u (the file\'s column)' : 'Excitation u (from the .msl file)', yLabel: 'u (0..1)', yInclude: [0, 1],
            series: [excitationSeries(L, ln, LEFT, t1), excitationSeries(R, rn, RIGHT, t1)] });
    chart({ title: 'Activation a', yLabel: 'a (0..1)', yInclude: [0, 1],
            series: [{ name: ln, x: m.t, y: m.a[0], color: LEFT }, { name: rn, x: m.t, y: m.a[1], color: RIGHT }] });
    var l0 = [L.l0, R.l0];
    var rel = [0, 1].map(function (s) { return m.l[s].map(function (v) { return v / l0[s]; }); });
    /* Where each fiber can make active force: its bounds as lines in the
     * entrant's colour (one grey line where the two agree), the range beyond
     * them shaded; the y axis takes in the bounds, so a fiber's distance to
     * the end of its force-length curve is read off the chart. */
    var bounds = [], bands = [], yInc = [1];
    [[L, LEFT, 'left'], [R, RIGHT, 'right']].forEach(function (p, s) {
      if (!p[0].fal) return;
      [0, 1].forEach(function (b) {
        var y = p[0].fal[b];
        if (!isFinite(y) || y < 0 || y > 3) return;
        yInc.push(y);
        var twin = s === 1 && bounds[b] && Math.abs(L.fal[b] - y) < 1e-9;
        if (twin) { bounds[b].color = '#777'; bounds[b].label = 'no active force ' + (b ? 'above' : 'below'); return; }
        var line = { y: y, color: p[1], dash: '6,3', width: 1.5, align: 'right', below: b === 0,
                     label: 'no active force ' + (b ? 'above' : 'below') + ' (' + p[2] + ')' };
        if (s === 0) bounds[b] = line; else bounds.push(line);
      });
    });
    bounds = bounds.filter(Boolean);
    if (L.fal && R.fal) {
      var lo = Math.max(L.fal[0], R.fal[0]), hi = Math.min(L.fal[1], R.fal[1]);
      bands.push({ y0: -10, y1: lo, color: '#f6e4e4' }, { y0: hi, y1: 10, color: '#f6e4e4' });
    }
    /* tow view: a .mot file without l0 header lines (not written by tow)
     * has no l0, so its fiber lengths are in mm; an absent side needs none. */
    if (!((L.absent || L.l0 > 0) && (R.absent || R.l0 > 0)))
      chart({ title: 'Fiber length (no l0 in a .mot file)', yLabel: 'l (mm)',
              series: [0, 1].map(function (s) { return { name: s ? rn : ln, x: m.t, y: m.l[s].map(function (v) { return 1000 * v; }), color: s ? RIGHT : LEFT }; }) });
    else
    chart({ title: 'Fiber length / l0', yLabel: 'l / l0', yInclude: yInc, bands: bands,
            hlines: [{ y: 1, label: 'l0: peak active force' }].concat(bounds),
            series: [{ name: ln, x: m.t, y: rel[0], color: LEFT }, { name: rn, x: m.t, y: rel[1], color: RIGHT }] });
    chart({ title: 'Tendon force', yLabel: 'force (N)', yInclude: [0],
            series: [{ name: ln, x: m.t, y: m.f[0], color: LEFT }, { name: rn, x: m.t, y: m.f[1], color: RIGHT }] });
    chart({ title: 'Block position x (below 0: toward the left entry)', yLabel: 'x (mm)', yInclude: [0],
            series: [{ name: 'x', x: m.t, y: m.x.map(function (v) { return 1000 * v; }), color: '#000' }],
            points: [{ x: t1, y: 1000 * m.x[m.x.length - 1], label: 'x(1) = ' + m.x1_mm + ' mm', color: '#b00' }] });
    return drawn;
  }

  /* ids: the elements' ids (select, charts, anim, time, play, info, zoom);
   * ids.chartOpts, optional: passed to the charts (see matchCharts). */
  function create(D, ids) {
    var sel = document.getElementById(ids.select), charts = document.getElementById(ids.charts);
    var anim = document.getElementById(ids.anim), slider = document.getElementById(ids.time);
    var play = document.getElementById(ids.play), info = document.getElementById(ids.info);
    var zoom = document.getElementById(ids.zoom);
    var gear = ids.gear ? document.getElementById(ids.gear) : null;  /* tow view: speed, x real time */
    var cur = null, curIndex = -1, k = 0, timer = null, drawn = [];
    var scene = null;

    /* ---- The animation: world coordinates in mm, x = 0 the track centre;
     * supports' inner faces at -350 and +350 mm, the block 100 mm wide.
     * The upper strip is the whole track at one scale, so both supports and
     * both muscles are always in view; the lower strip is a magnifier of the
     * block's centre at the zoom chosen (automatic: fit this match when it
     * moves less than 25 mm), with its own ruler and scale bar. */
    function buildScene(m) {
      while (anim.firstChild) anim.removeChild(anim.firstChild);
      var W = 720, H = 250;
      anim.setAttribute('viewBox', '0 0 ' + W + ' ' + H);
      anim.setAttribute('height', H);
      var maxAbs = 0;
      m.x.forEach(function (v) { maxAbs = Math.max(maxAbs, Math.abs(1000 * v)); });
      var mode = zoom.value;
      if (mode === 'auto') mode = maxAbs < 25 ? 'fit' : 'track';
      var half = 380;
      if (mode === 'fit') {
        var t = TowChart.niceTicks(-Math.max(maxAbs, 0.05) * 1.3, Math.max(maxAbs, 0.05) * 1.3);
        half = Math.max(Math.abs(t.lo), Math.abs(t.hi));
      } else if (mode !== 'track') {
        half = 380 / +mode;
      }
      var S0 = (W / 2 - 10) / 380, S = (W / 2 - 10) / half;   /* px per mm: track, magnifier */
      function P0(mm) { return W / 2 + mm * S0; }
      function P(mm) { return W / 2 + mm * S; }
      var g = el('g', {}, anim);
      function ruler(y, lo, hi, scale, where) {
        var tk = TowChart.niceTicks(lo, hi);
        el('line', { x1: 0, y1: y, x2: W, y2: y, stroke: '#999' }, g);
        tk.values.forEach(function (v) {
          var px = where(v);
          if (px < 0 || px > W) return;
          el('line', { x1: px, y1: y - 4, x2: px, y2: y + 4, stroke: '#777' }, g);
          var t = el('text', { x: px, y: y + 14, 'font-size': 10, 'text-anchor': 'middle', fill: '#555' }, g);
          t.textContent = TowChart.fmt(v, tk.decimals);
          var bb = t.getBBox();
          if (bb.x < 1 || bb.x + bb.width > W - 60) g.removeChild(t);
        });
        var unit = el('text', { x: W - 4, y: y + 14, 'font-size': 10, 'text-anchor': 'end', fill: '#555' }, g);
        unit.textContent = 'x (mm)';
      }
      /* The whole track. */
      el('line', { x1: P0(0), y1: 34, x2: P0(0), y2: 106, stroke: '#bbb', 'stroke-dasharray': '4,4' }, g);
      el('rect', { x: P0(-370), y: 34, width: 20 * S0, height: 72, fill: '#555' }, g);
      el('rect', { x: P0(350), y: 34, width: 20 * S0, height: 72, fill: '#555' }, g);
      var m1 = el('rect', { y: 62, height: 16 }, g), m2 = el('rect', { y: 62, height: 16 }, g);
      var blk = el('rect', { y: 42, height: 56, width: 100 * S0, fill: '#d9b36c', stroke: '#7a5a1a' }, g);
      var mark = el('line', { y1: 38, y2: 102, stroke: '#b00', 'stroke-width': 1.5 }, g);
      ruler(112, -380, 380, S0, P0);
      /* The magnifier: its window on the track, and the block's centre in it. */
      var zoomed = half < 379;
      var lens = el('rect', { y: 36, height: 68, fill: 'none', stroke: '#0a7', 'stroke-width': 1, 'stroke-dasharray': '3,2' }, g);
      lens.setAttribute('x', P0(-half)); lens.setAttribute('width', Math.max(1, 2 * half * S0));
      if (zoomed) {
        el('line', { x1: P0(-half), y1: 104, x2: 2, y2: 140, stroke: '#0a7', 'stroke-width': 0.8 }, g);
        el('line', { x1: P0(half), y1: 104, x2: W - 2, y2: 140, stroke: '#0a7', 'stroke-width': 0.8 }, g);
      }
      el('rect', { x: 1, y: 140, width: W - 2, height: 62, fill: '#f7fbf8', stroke: '#0a7', 'stroke-width': 0.8 }, g);
      var zl = el('text', { x: 6, y: 153, 'font-size': 10.5, fill: '#075' }, g);
      zl.textContent = zoomed ? 'magnified ' + TowChart.fmt(380 / half, 380 / half >= 10 ? 0 : 1) + 'x: the block\u2019s centre (red)' : 'the block\u2019s centre (red), whole track';
      var face1 = el('rect', { y: 158, height: 34, fill: '#ecd9ae' }, g), face2 = el('rect', { y: 158, height: 34, fill: '#ecd9ae' }, g);
      el('line', { x1: P(0), y1: 156, x2: P(0), y2: 196, stroke: '#999', 'stroke-dasharray': '4,4' }, g);
      var mark2 = el('line', { y1: 156, y2: 196, stroke: '#b00', 'stroke-width': 2 }, g);
      ruler(196, -half, half, S, P);
      /* Scale bar of the magnifier: a nice length near a fifth of the window. */
      var bar = TowChart.niceTicks(0, half * 0.4).step;
      el('line', { x1: 10, y1: 236, x2: 10 + bar * S, y2: 236, stroke: '#000', 'stroke-width': 3 }, g);
      var bl = el('text', { x: 14 + bar * S, y: 240, 'font-size': 10.5 }, g);
      bl.textContent = TowChart.fmt(bar, Math.max(0, -Math.floor(Math.log10(bar) + 1e-9))) + ' mm (magnifier)';
      var lab = el('text', { x: W / 2, y: 14, 'font-size': 12, 'text-anchor': 'middle' }, g);
      var n1 = el('text', { x: 4, y: 28, 'font-size': 11, fill: LEFT }, g);
      var n2 = el('text', { x: W - 4, y: 28, 'font-size': 11, fill: RIGHT, 'text-anchor': 'end' }, g);
      function fitText(t, text, maxW) {
        t.textContent = text;
        var s = text;
        while (t.getComputedTextLength() > maxW && s.length > 4) { s = s.slice(0, -2); t.textContent = s + '\u2026'; }
      }
      fitText(n1, 'muscle 1 (left): ' + D.entries[m.left].id, W / 2 - 60);
      fitText(n2, 'muscle 2 (right): ' + D.entries[m.right].id, W / 2 - 60);
      scene = { P0: P0, P: P, m1: m1, m2: m2, blk: blk, mark: mark, mark2: mark2, face1: face1, face2: face2, lab: lab, W: W };
    }

    function frame(i) {
      if (!cur || !scene) return;
      k = i;
      var m = cur, xmm = 1000 * m.x[i], P0 = scene.P0, P = scene.P, W = scene.W;
      function clampX(v) { return Math.max(0, Math.min(W, v)); }
      var lf = P0(xmm - 50), rf = P0(xmm + 50), ls = P0(-350), rs = P0(350);
      scene.m1.setAttribute('x', ls); scene.m1.setAttribute('width', D.entries[m.left].absent ? 0 : Math.max(0, lf - ls)); scene.m1.setAttribute('fill', col(m.a[0][i]));
      scene.m2.setAttribute('x', rf); scene.m2.setAttribute('width', D.entries[m.right].absent ? 0 : Math.max(0, rs - rf)); scene.m2.setAttribute('fill', col(m.a[1][i]));
      scene.blk.setAttribute('x', lf);
      scene.mark.setAttribute('x1', P0(xmm)); scene.mark.setAttribute('x2', P0(xmm));
      /* The magnifier: the block's body (tan) where it is in the window. */
      var c = P(xmm), a = clampX(P(xmm - 50)), b = clampX(P(xmm + 50));
      scene.face1.setAttribute('x', a); scene.face1.setAttribute('width', Math.max(0, c - a));
      scene.face2.setAttribute('x', c); scene.face2.setAttribute('width', Math.max(0, b - c));
      var cc = clampX(c);
      scene.mark2.setAttribute('x1', cc); scene.mark2.setAttribute('x2', cc);
      scene.lab.textContent = 't = ' + m.t[i].toFixed(3) + ' s   x = ' + TowChart.fmt(xmm, 3) + ' mm   a = ' + m.a[0][i].toFixed(2) + ' / ' + m.a[1][i].toFixed(2);
      drawn.forEach(function (d) { d.setCursor(m.t[i]); });
      slider.value = i;
    }

    function drawCharts(m) {
      while (charts.firstChild) charts.removeChild(charts.firstChild);
      drawn = matchCharts(charts, D, m, true, ids.chartOpts);
    }

    function show(i) {
      var m = D.matches[i];
      if (!m) return;
      stop();
      cur = m; curIndex = i;
      var L = D.entries[m.left], R = D.entries[m.right];
      info.textContent = m.info || m.label + ': ' + L.id + ' (left) vs ' + R.id + ' (right): x(1) = ' + m.x1_mm + ' mm, ' +
        D.entries[m.winner].id + ' wins' + (m.tiebreak !== 'none' ? ' on the tie-break ' + m.tiebreak + (m.seed_drawn ? ' (drawn)' : '') : '') +
        (m.ok === false ? ' (simulation failed: failure rule)' : '');
      document.querySelectorAll('.match.sel').forEach(function (e) { e.classList.remove('sel'); });
      var box = document.getElementById('match-' + i);
      if (box) box.classList.add('sel');
      sel.value = i;
      if (!m.t || !m.t.length) {
        while (charts.firstChild) charts.removeChild(charts.firstChild);
        charts.textContent = '(no curves: the run was made with --no-motion, or the league was too large)';
        while (anim.firstChild) anim.removeChild(anim.firstChild);
        cur = null;
        return;
      }
      drawCharts(m);
      buildScene(m);
      slider.max = m.t.length - 1;
      frame(0);
    }
    function stop() { if (timer) { clearInterval(timer); timer = null; } play.textContent = 'play'; }
    play.addEventListener('click', function () {
      if (timer) { stop(); return; }
      if (!cur) return;
      if (k >= cur.t.length - 1) k = 0;
      play.textContent = 'pause';
      /* With a gear: the motion's own clock times the gear (sample spacing
       * does not matter); without: one sample per tick, as before. */
      var t0 = cur.t[k], started = Date.now();
      timer = setInterval(function () {
        if (k >= cur.t.length - 1) { stop(); return; }
        if (!gear) { frame(k + 1); return; }
        var target = t0 + (Date.now() - started) / 1000 * (+gear.value), i = k;
        while (i < cur.t.length - 1 && cur.t[i + 1] <= target) i++;
        if (i > k) frame(i);
      }, 20);
    });
    slider.addEventListener('input', function () { stop(); frame(+slider.value); });
    sel.addEventListener('change', function () { show(+sel.value); });
    zoom.addEventListener('change', function () { if (cur) { buildScene(cur); frame(k); } });
    var resizeTimer = null;
    window.addEventListener('resize', function () {
      clearTimeout(resizeTimer);
      resizeTimer = setTimeout(function () { if (cur) { drawCharts(cur); frame(k); } }, 150);
    });
    return { show: show, current: function () { return curIndex; },
             play: function () { show(curIndex); play.click(); },      /* from the start */
             playing: function () { return !!timer; }, stop: stop };
  }

  return { create: create, charts: matchCharts, colour: col };
})();
