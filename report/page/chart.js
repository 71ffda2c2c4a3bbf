/* chart.js - the one chart module of the pages: the match viewer, the league
 * viewer and the entry reports all draw with TowChart.draw.
 *
 * What it promises, because a class reads these charts from the back row:
 * axes with nice-number ticks (4 to 6 per axis), a unit on every axis, a zero
 * line whenever zero is in range, signs always shown, and no text outside its
 * SVG: every label is measured (getBBox) before the margins are chosen, end
 * labels are pulled inside, a title too wide is shortened with its full text
 * in a tooltip. Nodes are built with createElementNS and textContent only. */
var TowChart = (function () {
  'use strict';
  var NS = 'http://www.w3.org/2000/svg';

  function el(name, attrs, parent) {
    var e = document.createElementNS(NS, name);
    for (var k in attrs) if (Object.prototype.hasOwnProperty.call(attrs, k)) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }

  /* Heckbert's nice numbers: a step of 1, 2, 2.5 or 5 times a power of ten
   * that gives between 4 and 6 ticks over [lo, hi] (fewer only when the
   * range is tiny against its values). */
  function niceTicks(lo, hi) {
    if (!(hi > lo)) { var c = isFinite(lo) ? lo : 0, d = Math.abs(c) > 0 ? Math.abs(c) * 0.1 : 1; lo = c - d; hi = c + d; }
    var span = hi - lo, best = null;
    [4, 5, 6, 3].some(function (n) {
      var raw = span / (n - 1), p = Math.pow(10, Math.floor(Math.log10(raw)));
      return [1, 2, 2.5, 5, 10].some(function (m) {
        var step = m * p, a = Math.floor(lo / step + 1e-9) * step, b = Math.ceil(hi / step - 1e-9) * step;
        var count = Math.round((b - a) / step) + 1;
        if (count >= 4 && count <= 6) { best = { lo: a, hi: b, step: step }; return true; }
        return false;
      });
    });
    if (!best) {
      var st = span / 4, pp = Math.pow(10, Math.floor(Math.log10(st)));
      st = Math.ceil(st / pp) * pp;
      best = { lo: Math.floor(lo / st) * st, hi: Math.ceil(hi / st) * st, step: st };
    }
    var dec = 0;
    while (dec < 8 && Math.abs(Math.round(best.step * Math.pow(10, dec)) - best.step * Math.pow(10, dec)) > 1e-6 * best.step * Math.pow(10, dec)) dec++;
    var values = [];
    for (var v = best.lo, i = 0; v <= best.hi + best.step * 1e-6 && i < 20; i++, v = best.lo + i * best.step) values.push(v);
    best.values = values;
    best.decimals = dec;
    return best;
  }

  /* A tick value with a fixed number of decimals; never "-0". */
  function fmt(v, decimals) {
    var s = v.toFixed(decimals);
    if (/^-0(\.0+)?$/.test(s)) s = s.slice(1);
    return s;
  }

  /* Width of a text as the browser will draw it in the chart's font
   * (sans-serif), measured on a canvas: the same font metrics as SVG text,
   * without a layout of the page per label (a page of 128 entry reports
   * draws 600 charts). */
  var canvas = null;
  function measurer() {
    if (!canvas) canvas = document.createElement('canvas').getContext('2d');
    return function (text, size, weight) {
      canvas.font = (weight || 'normal') + ' ' + size + 'px sans-serif';
      return { w: canvas.measureText(text).width, h: size };
    };
  }

  function extent(series, key, acc) {
    series.forEach(function (s) {
      (s[key] || []).forEach(function (v) { if (isFinite(v)) { if (v < acc[0]) acc[0] = v; if (v > acc[1]) acc[1] = v; } });
    });
    return acc;
  }

  /* Draw one chart into parent; spec:
   *   title, xLabel, yLabel (with units), width, height (px)
   *   series: [{name, x: [], y: [], color, dash, step (draw as steps), width}]
   *   bands: [{y0, y1, label, color}]   shaded horizontal ranges
   *   hlines: [{y, label, color, dash, align ('right'), below}]  reference lines
   *   points: [{x, y, label, color}]    marked points
   *   yInclude: [values]                 kept in the y range (e.g. 0, 1)
   * Returns {svg, setCursor(x)}. */
  function draw(parent, spec) {
    var W = spec.width || 360, H = spec.height || 210;
    var svg = el('svg', { width: W, height: H, viewBox: '0 0 ' + W + ' ' + H, 'class': 'chart', 'font-family': 'sans-serif' }, parent);
    var measure = measurer(), series = spec.series || [];
    var xr = extent(series, 'x', [Infinity, -Infinity]);
    var yr = extent(series, 'y', [Infinity, -Infinity]);
    (spec.points || []).forEach(function (p) { if (isFinite(p.y)) { yr[0] = Math.min(yr[0], p.y); yr[1] = Math.max(yr[1], p.y); } });
    (spec.yInclude || []).forEach(function (v) { yr[0] = Math.min(yr[0], v); yr[1] = Math.max(yr[1], v); });
    if (!isFinite(xr[0])) xr = [0, 1];
    if (!isFinite(yr[0])) yr = [0, 1];
    var xt = niceTicks(xr[0], xr[1]), yt = niceTicks(yr[0], yr[1]);
    if (spec.xTight) { xt.lo = xr[0]; xt.hi = xr[1]; xt.values = xt.values.filter(function (v) { return v >= xr[0] - 1e-9 * xt.step && v <= xr[1] + 1e-9 * xt.step; }); }
    var FS = 11, TFS = 12.5;
    var ylabels = yt.values.map(function (v) { return fmt(v, yt.decimals); });
    var yw = 0;
    ylabels.forEach(function (s) { yw = Math.max(yw, measure(s, FS).w); });
    var L = Math.ceil(yw) + 8 + (spec.yLabel ? 16 : 0) + 2;
    var xlabels = xt.values.map(function (v) { return fmt(v, xt.decimals); });
    var lastW = xlabels.length ? measure(xlabels[xlabels.length - 1], FS).w : 0;
    var R = Math.max(10, Math.ceil(lastW / 2) + 3);

    /* Title, shortened with an ellipsis to fit; the full text as a tooltip. */
    var title = spec.title || '', tw = measure(title, TFS, 'bold').w;
    var shown = title;
    while (tw > W - 8 && shown.length > 4) { shown = shown.slice(0, -2); tw = measure(shown + '\u2026', TFS, 'bold').w; }
    if (shown !== title) shown += '\u2026';
    var t = el('text', { x: 4, y: 14, 'font-size': TFS, 'font-weight': 'bold' }, svg);
    t.textContent = shown;
    if (shown !== title) el('title', {}, t).textContent = title;

    /* Legend rows under the title, wrapped to the width. */
    var rows = [[]], rowW = 0, lx = [];
    series.forEach(function (s, i) {
      if (!s.name) return;
      var label = s.name.length > 40 ? s.name.slice(0, 39) + '\u2026' : s.name;
      var w = 18 + measure(label, FS).w + 10;
      if (rowW + w > W - 8 && rows[rows.length - 1].length) { rows.push([]); rowW = 0; }
      rows[rows.length - 1].push({ s: s, label: label, full: s.name, x: 4 + rowW });
      rowW += w;
    });
    var T = 20 + (rows[0].length ? rows.length * 14 : 0) + 6;
    var B = 16 + (spec.xLabel ? 15 : 0) + 4;
    rows.forEach(function (row, r) {
      row.forEach(function (it) {
        var y = 20 + r * 14 + 6;
        el('line', { x1: it.x, y1: y - 4, x2: it.x + 14, y2: y - 4, stroke: it.s.color, 'stroke-width': 2.5, 'stroke-dasharray': it.s.dash || '' }, svg);
        var lt = el('text', { x: it.x + 18, y: y, 'font-size': FS, fill: '#222' }, svg);
        lt.textContent = it.label;
        if (it.label !== it.full) el('title', {}, lt).textContent = it.full;
      });
    });

    var pw = W - L - R, ph = H - T - B;
    function X(v) { return L + pw * (v - xt.lo) / (xt.hi - xt.lo); }
    function Y(v) { return T + ph * (yt.hi - v) / (yt.hi - yt.lo); }
    var plot = el('g', {}, svg);
    (spec.bands || []).forEach(function (b) {
      var y0 = Math.max(yt.lo, Math.min(yt.hi, b.y0)), y1 = Math.max(yt.lo, Math.min(yt.hi, b.y1));
      if (y1 <= y0) return;
      el('rect', { x: L, y: Y(y1), width: pw, height: Y(y0) - Y(y1), fill: b.color || '#e6f2e6' }, plot);
      if (b.label) {
        var bw = measure(b.label, 10).w;
        if (bw < pw - 8 && Y(y0) - Y(y1) > 12) {
          /* At the band's lower edge, away from the reference lines near its top. */
          var bt = el('text', { x: L + pw - 4, y: Y(y0) - 4, 'font-size': 10, 'text-anchor': 'end', fill: '#4a7a4a' }, plot);
          bt.textContent = b.label;
        }
      }
    });
    yt.values.forEach(function (v, i) {
      var y = Y(v), zero = Math.abs(v) < yt.step * 1e-6;
      el('line', { x1: L, y1: y, x2: L + pw, y2: y, stroke: zero ? '#555' : '#e4e4e4', 'stroke-width': zero ? 1.2 : 1 }, plot);
      var lab = el('text', { x: L - 5, y: y + 4, 'font-size': FS, 'text-anchor': 'end' }, svg);
      lab.textContent = ylabels[i];
    });
    xt.values.forEach(function (v, i) {
      var x = X(v), w = measure(xlabels[i], FS).w;
      el('line', { x1: x, y1: T, x2: x, y2: T + ph, stroke: Math.abs(v) < xt.step * 1e-6 ? '#999' : '#f0f0f0' }, plot);
      var cx = Math.max(w / 2 + 1, Math.min(W - w / 2 - 1, x));
      var lab = el('text', { x: cx, y: T + ph + 13, 'font-size': FS, 'text-anchor': 'middle' }, svg);
      lab.textContent = xlabels[i];
    });
    el('rect', { x: L, y: T, width: pw, height: ph, fill: 'none', stroke: '#888' }, plot);
    (spec.hlines || []).forEach(function (h) {
      if (!(h.y >= yt.lo && h.y <= yt.hi)) return;
      el('line', { x1: L, y1: Y(h.y), x2: L + pw, y2: Y(h.y), stroke: h.color || '#777', 'stroke-dasharray': h.dash || '4,3', 'stroke-width': h.width || 1 }, plot);
      if (h.label) {
        var hw = measure(h.label, 10).w;
        if (hw < pw - 8) {
          /* Above the line when there is room (or when asked), else below. */
          var above = h.below ? Y(h.y) + 11 > T + ph : Y(h.y) - T > 14;
          var right = h.align === 'right';
          var ht = el('text', { x: right ? L + pw - 4 : L + 4, y: above ? Y(h.y) - 3 : Y(h.y) + 11, 'font-size': 10,
                                fill: h.textColor || h.color || '#555', 'text-anchor': right ? 'end' : 'start' }, plot);
          ht.textContent = h.label;
        }
      }
    });
    if (spec.xLabel) {
      var xl = el('text', { x: L + pw / 2, y: H - 5, 'font-size': FS, 'text-anchor': 'middle', fill: '#333' }, svg);
      xl.textContent = spec.xLabel;
    }
    if (spec.yLabel) {
      var yl = el('text', { x: 0, y: 0, 'font-size': FS, 'text-anchor': 'middle', fill: '#333', transform: 'translate(11,' + (T + ph / 2) + ') rotate(-90)' }, svg);
      var shownY = spec.yLabel, yw2 = measure(shownY, FS).w;
      while (yw2 > ph && shownY.length > 4) { shownY = shownY.slice(0, -2); yw2 = measure(shownY + '\u2026', FS).w; }
      yl.textContent = shownY === spec.yLabel ? shownY : shownY + '\u2026';
      if (shownY !== spec.yLabel) el('title', {}, yl).textContent = spec.yLabel;
    }

    /* The curves, clipped to the plot area. */
    var clipId = 'clip' + Math.random().toString(36).slice(2);
    var cp = el('clipPath', { id: clipId }, svg);
    el('rect', { x: L, y: T, width: pw, height: ph }, cp);
    var curves = el('g', { 'clip-path': 'url(#' + clipId + ')' }, svg);
    series.forEach(function (s) {
      var d = [], n = Math.min(s.x.length, s.y.length), pen = false;
      for (var j = 0; j < n; j++) {
        if (!isFinite(s.y[j]) || !isFinite(s.x[j])) { pen = false; continue; }
        if (s.breaks && s.breaks[j]) pen = false;   /* a jump: not joined by a line */
        var px = X(s.x[j]).toFixed(1), py = Y(s.y[j]).toFixed(1);
        if (!pen) { d.push('M' + px + ',' + py); pen = true; }
        else if (s.step) d.push('H' + px + 'V' + py);
        else d.push('L' + px + ',' + py);
      }
      if (s.step && n) d.push('H' + X(xt.hi).toFixed(1));
      el('path', { d: d.join(''), fill: 'none', stroke: s.color, 'stroke-width': s.width || 1.8, 'stroke-dasharray': s.dash || '', 'stroke-linejoin': 'round' }, curves);
      if (s.markers) for (var k = 0; k < n; k++) if (isFinite(s.y[k])) el('circle', { cx: X(s.x[k]), cy: Y(s.y[k]), r: 2.6, fill: s.color }, curves);
    });
    /* Marked points with a label kept inside the plot. */
    (spec.points || []).forEach(function (p) {
      if (!isFinite(p.x) || !isFinite(p.y)) return;
      var px = X(p.x), py = Y(p.y);
      /* Outside the curves' clip: a point at the plot's edge keeps its whole circle
       * (the right margin R is wider than the circle). */
      el('circle', { cx: px, cy: py, r: 5, fill: 'none', stroke: p.color || '#000', 'stroke-width': 2, 'class': 'marker' }, svg);
      if (!p.label) return;
      var w = measure(p.label, 10.5).w;
      var lx2 = px + 8 + w > L + pw - 2 ? px - 8 - w : px + 8;
      lx2 = Math.max(L + 2, lx2);
      var ly = py - 8 < T + 10 ? py + 16 : py - 8;
      var pt = el('text', { x: lx2, y: ly, 'font-size': 10.5, fill: p.color || '#000' }, svg);
      pt.textContent = p.label;
    });
    var cursor = null;
    if (spec.cursor) cursor = el('line', { x1: L, y1: T, x2: L, y2: T + ph, stroke: '#0a0', 'stroke-width': 1.2 }, svg);
    return {
      svg: svg,
      setCursor: function (x) { if (!cursor) return; var v = Math.max(L, Math.min(L + pw, X(x))); cursor.setAttribute('x1', v); cursor.setAttribute('x2', v); }
    };
  }

  /* Width per chart so that `cols` charts fit the container. */
  function layout(container, minWidth) {
    /* A container may ask for narrower charts (the lab draft: two per row on A4). */
    if (container.getAttribute && container.getAttribute('data-min-width')) minWidth = +container.getAttribute('data-min-width');
    var avail = Math.max(260, (container.clientWidth || 800) - 4);
    var cols = Math.max(1, Math.floor((avail + 8) / ((minWidth || 330) + 8)));
    cols = Math.min(cols, 3);
    return Math.floor((avail - (cols - 1) * 8) / cols) - 8;   /* borders and rounding */
  }

  return { draw: draw, niceTicks: niceTicks, fmt: fmt, el: el, layout: layout, NS: NS };
})();
