/* editor.js - the live muscle editor (`tow edit`, /edit of `tow serve`).
 *
 * The page keeps the file's text as the server last gave it and the values
 * the student chose; on every change it sends both to /api/try (at most one
 * request in flight and one every MIN_GAP_MS, so never more than ~20 a
 * second), and draws what comes back: the verdict of `tow check`, each
 * variable's legal interval, the derived quantities, the margins and the
 * chosen match (TowViewer). Nothing is computed here that the server knows:
 * every limit, quantity and curve is the answer's. Nodes are built with
 * createElement and textContent only. */
var TowEditor = (function () {
  'use strict';
  var MIN_GAP_MS = 50;            /* at most 20 requests a second */
  var DERIVED = [['volume', 'volume'], ['power', 'power'], ['excitation_integral', 'excitation integral'],
                 ['tau_gap', 'tau gap (deact - act)'], ['vmax', 'vmax']];
  var mode = document.body.getAttribute('data-mode') || 'edit';
  var S = { text: '', file: '', opponents: [], opponent: 0, cur: null, exc: null, keys: [] };
  var history = [], hIndex = -1;
  var inflight = false, pending = false, lastSent = 0, timer = null, seq = 0;
  var answer = null, rows = {}, dragging = null;
  var D = { entries: [], matches: [] }, viewer = null;
  var token = '';

  function $(id) { return document.getElementById(id); }
  function el(tag, cls, parent, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function status(text, bad) { var s = $('status'); s.textContent = text; s.className = bad ? 'error' : ''; }
  function fmt(v, unit) {
    if (v === null || v === undefined || !isFinite(v)) return '-';
    var a = Math.abs(v), s = a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(3) : String(+v.toPrecision(5));
    return s + (unit ? ' ' + unit : '');
  }
  function headers() { return token ? { Authorization: 'Bearer ' + token } : {}; }

  /* ---- Requests ---- */

  function setJSON() {
    var o = {};
    S.keys.forEach(function (k) { o[k] = S.cur[k]; });
    if (S.exc) o.excitation = { format: S.exc.format, points: S.exc.points.map(function (p) { return [p[0], p[1]]; }) };
    return JSON.stringify(o);
  }
  function form(extra) {
    var f = new FormData();
    f.append('file', new Blob([S.text], { type: 'text/plain' }), S.file || 'entry.msl');
    if (S.cur) f.append('set', setJSON());
    f.append('opponent', String(S.opponent));
    for (var k in extra) if (Object.prototype.hasOwnProperty.call(extra, k)) f.append(k, extra[k]);
    return f;
  }
  function schedule() {
    pending = true;
    /* Busy from the change on, not from the send: an answer to an earlier
     * change must not look like the answer to this one while it waits for
     * its turn (MIN_GAP_MS). */
    document.body.setAttribute('data-busy', '1');
    if (inflight || timer) return;
    var wait = Math.max(0, lastSent + MIN_GAP_MS - Date.now());
    timer = setTimeout(function () { timer = null; send(); }, wait);
  }
  function send() {
    if (inflight || !pending) return;
    inflight = true; pending = false; lastSent = Date.now();
    var my = ++seq;
    document.body.setAttribute('data-busy', '1');
    fetch('api/try', { method: 'POST', body: form({}), headers: headers() })
      .then(function (r) { return r.json().then(function (j) { return { ok: r.ok, j: j }; }); })
      .then(function (res) {
        inflight = false;
        if (!res.ok) { status(res.j.error || 'the server refused the request', true); }
        else { render(res.j); document.body.setAttribute('data-answered', String(my)); }
        if (pending) schedule(); else document.body.removeAttribute('data-busy');
      })
      .catch(function (e) {
        inflight = false; status('no answer from the server: ' + e.message, true);
        if (pending) schedule(); else document.body.removeAttribute('data-busy');
      });
  }

  /* ---- History ---- */

  function snapshot() { return JSON.stringify({ cur: S.cur, exc: S.exc }); }
  function commit() {
    var s = snapshot();
    if (hIndex >= 0 && history[hIndex] === s) return;
    history = history.slice(0, hIndex + 1);
    history.push(s);
    hIndex = history.length - 1;
    buttons();
  }
  function restore(i) {
    hIndex = i;
    var o = JSON.parse(history[i]);
    S.cur = o.cur; S.exc = o.exc;
    S.keys.forEach(function (k) { showValue(k); });
    $('exc-format').value = S.exc ? S.exc.format : 'step_function';
    drawExcitation();
    buttons();
    schedule();
  }
  function buttons() { $('undo').disabled = hIndex <= 0; $('redo').disabled = hIndex >= history.length - 1; }

  /* ---- Design variables ---- */

  function niceValue(v, lo, hi) {
    var step = Math.pow(10, Math.floor(Math.log10(hi - lo)) - 3);
    return +(Math.round(v / step) * step).toPrecision(12);
  }
  function buildRows(design) {
    var box = $('vars');
    while (box.firstChild) box.removeChild(box.firstChild);
    rows = {};
    design.forEach(function (d) {
      var r = el('div', 'var', box);
      r.setAttribute('data-key', d.key);
      var lab = el('label', '', r, d.key + ' ');
      el('span', 'unit', lab, '(' + d.unit + ')');
      var sl = el('div', 'slider', r);
      el('div', 'track', sl);
      var band = el('div', 'band', sl), e1 = el('div', 'edge', sl), e2 = el('div', 'edge', sl);
      var range = el('input', '', sl);
      range.type = 'range'; range.step = 'any'; range.setAttribute('aria-label', d.key);
      var num = el('input', '', r);
      num.type = 'number'; num.step = 'any'; num.setAttribute('aria-label', d.key + ' value');
      var msg = el('div', 'msg', r);
      var row = { el: r, range: range, num: num, band: band, e1: e1, e2: e2, msg: msg, d: d };
      rows[d.key] = row;
      range.addEventListener('input', function () {
        var v = niceValue(+range.value, +range.min, +range.max);
        if (!isFinite(v)) return;
        S.cur[d.key] = v; num.value = String(v); num.classList.remove('bad');
        schedule();
      });
      range.addEventListener('change', commit);
      num.addEventListener('input', function () {
        var t = num.value.trim(), v = Number(t);
        if (t === '' || !isFinite(v)) { num.classList.add('bad'); msg.textContent = 'not a number: type a value like 350 or 0.012'; return; }
        num.classList.remove('bad');
        S.cur[d.key] = v;
        if (v >= +range.min && v <= +range.max) range.value = String(v);
        schedule();
      });
      num.addEventListener('change', commit);
    });
  }
  function showValue(k) {
    var row = rows[k];
    if (!row) return;
    var v = S.cur[k];
    if (document.activeElement !== row.num) row.num.value = String(v);
    if (document.activeElement !== row.range) row.range.value = String(v);
  }
  function updateRows(a) {
    var failing = (a.rules || []).filter(function (r) { return r.status === 'fail'; });
    (a.design || []).forEach(function (d) {
      var row = rows[d.key];
      if (!row) return;
      row.d = d;
      row.range.min = String(Math.min(d.slider_min, S.cur[d.key]));
      row.range.max = String(Math.max(d.slider_max, S.cur[d.key]));
      showValue(d.key);
      var lo = +row.range.min, hi = +row.range.max;
      function pct(v) { return Math.max(0, Math.min(100, 100 * (v - lo) / (hi - lo))); }
      if (d.legal_min !== null && d.legal_max !== null) {
        row.band.style.display = ''; row.e1.style.display = ''; row.e2.style.display = '';
        row.band.style.left = pct(d.legal_min) + '%';
        row.band.style.width = Math.max(0.5, pct(d.legal_max) - pct(d.legal_min)) + '%';
        row.e1.style.left = pct(d.legal_min) + '%';
        row.e2.style.left = pct(d.legal_max) + '%';
        row.band.title = 'legal with the others held: ' + fmt(d.legal_min, d.unit) + ' to ' + fmt(d.legal_max, d.unit);
      } else {
        row.band.style.display = 'none'; row.e1.style.display = 'none'; row.e2.style.display = 'none';
      }
      var v = d.value, outside = d.legal_min !== null && (v < d.legal_min || v > d.legal_max);
      /* the rules the checker ties to this variable's line; outside its
       * interval, every broken rule on the muscle's numbers */
      var msgs = failing.filter(function (r) { return d.line > 0 && r.line === d.line; });
      if (outside && !msgs.length) msgs = failing.filter(function (r) { return !/^excitation/.test(r.rule); });
      var fail = outside || msgs.length > 0;
      row.el.classList.toggle('fail', fail);
      if (!row.num.classList.contains('bad'))
        row.msg.textContent = msgs.map(function (r) { return r.rule + ': ' + r.message; }).join('; ') ||
          (outside ? 'outside ' + fmt(d.legal_min, d.unit) + ' .. ' + fmt(d.legal_max, d.unit) + ' with the other values held' : '');
    });
  }
  function updateDerived(a) {
    var box = $('derived');
    while (box.firstChild) box.removeChild(box.firstChild);
    DERIVED.forEach(function (p) {
      var r = (a.rules || []).filter(function (x) { return x.rule === p[0]; })[0];
      if (!r) return;
      var q = el('div', 'q' + (r.status === 'fail' ? ' fail' : ''), box);
      q.setAttribute('data-rule', r.rule);
      el('span', 'name', q, p[1]);
      var bar = el('div', 'bar', q);
      var top = r.max !== null ? r.max : (r.value !== null ? r.value : 1);
      var scale = Math.max(top, r.value || 0) * 1.15 || 1;
      var fill = el('div', 'fill', bar);
      fill.style.width = Math.max(0, Math.min(100, 100 * (r.value || 0) / scale)) + '%';
      if (r.min !== null) { var l1 = el('div', 'lim', bar); l1.style.left = (100 * r.min / scale) + '%'; l1.title = 'min ' + fmt(r.min, r.unit); }
      if (r.max !== null) { var l2 = el('div', 'lim', bar); l2.style.left = (100 * r.max / scale) + '%'; l2.title = 'max ' + fmt(r.max, r.unit); }
      el('span', 'val', q, fmt(r.value, r.unit) + (r.max !== null ? ' / ' + fmt(r.max) : ''));
      el('div', 'msg', q, r.status === 'fail' ? r.message : '');
    });
    var probs = $('problems');
    while (probs.firstChild) probs.removeChild(probs.firstChild);
    var shown = {};
    DERIVED.forEach(function (p) { shown[p[0]] = 1; });
    var other = (a.violations || []).filter(function (v) { return !shown[v.rule]; });
    var warn = a.warnings || [];
    if (other.length || warn.length) {
      var ul = el('ul', '', probs);
      other.forEach(function (v) { el('li', '', ul, (v.line ? 'line ' + v.line + ': ' : '') + v.rule + ': ' + v.message); });
      warn.forEach(function (w) { el('li', '', ul, (w.line ? 'line ' + w.line + ': ' : '') + 'warning: ' + w.message); });
    }
  }

  /* ---- The excitation ---- */

  var EX = { W: 560, H: 230, L: 52, R: 12, T: 12, B: 34 };
  function ex(t) { return EX.L + (EX.W - EX.L - EX.R) * t / excT1(); }
  function ey(u) { return EX.T + (EX.H - EX.T - EX.B) * (1 - u); }
  function excT1() {
    var last = S.exc && S.exc.points.length ? S.exc.points[S.exc.points.length - 1][0] : 1;
    return Math.max(1, last);
  }
  function svg(name, attrs, parent) { return TowChart.el(name, attrs, parent); }
  function drawExcitation() {
    var g = $('exc');
    while (g.firstChild) g.removeChild(g.firstChild);
    svg('rect', { x: EX.L, y: EX.T, width: EX.W - EX.L - EX.R, height: EX.H - EX.T - EX.B, fill: '#fcfcfc', stroke: '#ccc' }, g);
    [0, 0.25, 0.5, 0.75, 1].forEach(function (u) {
      svg('line', { x1: EX.L, x2: EX.W - EX.R, y1: ey(u), y2: ey(u), stroke: '#eee' }, g);
      svg('text', { x: EX.L - 6, y: ey(u) + 4, 'font-size': 11, 'text-anchor': 'end' }, g).textContent = u.toFixed(2);
    });
    for (var t = 0; t <= excT1() + 1e-9; t += 0.25) {
      svg('line', { x1: ex(t), x2: ex(t), y1: EX.T, y2: EX.H - EX.B, stroke: '#eee' }, g);
      svg('text', { x: ex(t), y: EX.H - EX.B + 15, 'font-size': 11, 'text-anchor': 'middle' }, g).textContent = t.toFixed(2);
    }
    svg('text', { x: (EX.L + EX.W) / 2, y: EX.H - 4, 'font-size': 11, 'text-anchor': 'middle' }, g).textContent = 't (s)';
    svg('text', { x: 6, y: (EX.T + EX.H - EX.B) / 2 + 4, 'font-size': 12, 'font-style': 'italic' }, g).textContent = 'u';
    if (!S.exc) return;
    /* The curve the simulator uses, as the server drew it (for a spline);
     * steps and lines straight from the points. */
    var pts = S.exc.points, d = [];
    var curve = answer && answer.curve && answer.curve.t.length && S.exc.format === 'natural_cubic' && !dragging ? answer.curve : null;
    if (curve) {
      curve.t.forEach(function (tt, i) { d.push((i ? 'L' : 'M') + ex(tt).toFixed(1) + ',' + ey(Math.max(0, Math.min(1, curve.u[i]))).toFixed(1)); });
    } else {
      d.push('M' + ex(0).toFixed(1) + ',' + ey(pts[0][1]).toFixed(1));
      pts.forEach(function (p, i) {
        if (S.exc.format === 'step_function' && i > 0) d.push('L' + ex(p[0]).toFixed(1) + ',' + ey(pts[i - 1][1]).toFixed(1));
        d.push('L' + ex(p[0]).toFixed(1) + ',' + ey(p[1]).toFixed(1));
      });
    }
    d.push('L' + ex(excT1()).toFixed(1) + ',' + ey(pts[pts.length - 1][1]).toFixed(1));
    svg('path', { d: d.join(''), fill: 'none', stroke: '#1f5fbf', 'stroke-width': 2 }, g);
    pts.forEach(function (p, i) {
      var c = svg('circle', { cx: ex(p[0]), cy: ey(p[1]), r: 6, fill: '#fff', stroke: '#1f5fbf', 'stroke-width': 2, 'data-index': i }, g);
      c.addEventListener('pointerdown', function (e) { e.preventDefault(); e.stopPropagation(); dragging = { i: i }; g.setPointerCapture(e.pointerId); });
      c.addEventListener('dblclick', function (e) {
        e.stopPropagation();
        if (S.exc.points.length <= 1) { status('an excitation keeps at least one point', true); return; }
        S.exc.points.splice(i, 1); drawExcitation(); commit(); schedule();
      });
      var title = svg('title', {}, c);
      title.textContent = '(' + p[0] + ' s, ' + p[1] + ')';
    });
  }
  function excPoint(e) {
    var g = $('exc'), r = g.getBoundingClientRect();
    var sx = EX.W / r.width, sy = EX.H / r.height;
    var px = (e.clientX - r.left) * sx, py = (e.clientY - r.top) * sy;
    var t = (px - EX.L) / (EX.W - EX.L - EX.R) * excT1(), u = 1 - (py - EX.T) / (EX.H - EX.T - EX.B);
    return { t: Math.round(Math.max(0, t) * 1000) / 1000, u: Math.round(Math.max(0, Math.min(1, u)) * 100) / 100, inside: px >= EX.L && px <= EX.W - EX.R && py >= EX.T && py <= EX.H - EX.B };
  }
  function setupExcitation() {
    var g = $('exc');
    g.addEventListener('pointermove', function (e) {
      if (!dragging) return;
      var p = excPoint(e), pts = S.exc.points, i = dragging.i;
      /* times stay strictly increasing: a point moves between its neighbours */
      var lo = i > 0 ? pts[i - 1][0] + 0.001 : 0, hi = i < pts.length - 1 ? pts[i + 1][0] - 0.001 : Math.max(1, p.t);
      pts[i] = [+Math.max(lo, Math.min(hi, p.t)).toFixed(3), p.u];
      drawExcitation(); schedule();
    });
    function end() { if (dragging) { dragging = null; drawExcitation(); commit(); schedule(); } }
    g.addEventListener('pointerup', end);
    g.addEventListener('pointercancel', end);
    g.addEventListener('click', function (e) {
      if (!S.exc || e.target.tagName === 'circle') return;
      var p = excPoint(e);
      if (!p.inside) return;
      var pts = S.exc.points, k = 0;
      while (k < pts.length && pts[k][0] < p.t) k++;
      if (k < pts.length && pts[k][0] === p.t) return;
      pts.splice(k, 0, [p.t, p.u]);
      drawExcitation(); commit(); schedule();
    });
    $('exc-format').addEventListener('change', function () {
      if (!S.exc) return;
      S.exc.format = $('exc-format').value; drawExcitation(); commit(); schedule();
    });
  }
  function updateExcBar(a) {
    var box = $('exc-bar');
    while (box.firstChild) box.removeChild(box.firstChild);
    var r = (a.rules || []).filter(function (x) { return x.rule === 'excitation_integral'; })[0];
    if (!r) return;
    var q = el('div', 'q' + (r.status === 'fail' ? ' fail' : ''), box);
    q.setAttribute('data-rule', 'excitation_integral_bar');
    el('span', 'name', q, 'integral of u');
    var bar = el('div', 'bar', q), scale = Math.max(r.max || 1, r.value || 0) * 1.15;
    el('div', 'fill', bar).style.width = Math.min(100, 100 * (r.value || 0) / scale) + '%';
    if (r.max !== null) el('div', 'lim', bar).style.left = (100 * r.max / scale) + '%';
    el('span', 'val', q, fmt(r.value, 's') + (r.max !== null ? ' of ' + fmt(r.max, 's') : ''));
    el('div', 'msg', q, r.status === 'fail' ? r.message : '');
  }

  /* ---- Matches ---- */

  function updateMargins(a) {
    var box = $('margins');
    while (box.firstChild) box.removeChild(box.firstChild);
    var ms = a.matches || [];
    if (!ms.length) { el('p', 'hint', box, a.valid ? 'no opponents' : 'an illegal muscle does not play: fix what is red first'); return; }
    var big = 1e-6;
    ms.forEach(function (m) { big = Math.max(big, Math.abs(m.pull_m)); });
    var order = S.opponents.slice();
    order.forEach(function (name, idx) {
      var m = ms.filter(function (x) { return x.opponent === name; })[0];
      if (!m) return;
      var row = el('div', 'm ' + (m.won ? 'won' : 'lost') + (idx === S.opponent ? ' sel' : ''), box);
      row.setAttribute('data-opponent', name);
      el('span', 'name', row, name).title = name;
      var bar = el('div', 'bar', row);
      el('div', 'zero', bar);
      var f = el('div', 'fill', bar), w = 50 * Math.abs(m.pull_m) / big;
      f.style.width = w + '%';
      f.style.left = (m.pull_m >= 0 ? 50 : 50 - w) + '%';
      var txt = (m.pull_m >= 0 ? '+' : '') + (1000 * m.pull_m).toFixed(3) + ' mm ' + (m.won ? 'won' : 'lost') +
        (m.tiebreak !== 'none' ? ' (' + m.tiebreak + ')' : '') + (m.certain ? '' : ' ?');
      el('span', 'value', row, txt).title = m.certain ? '' : 'not certain within the solver bound';
      row.addEventListener('click', function () { chooseOpponent(idx); });
    });
  }
  function chooseOpponent(i) {
    S.opponent = i;
    $('opponent').value = String(i);
    schedule();
  }
  function updateMatch(a) {
    var m = (a.matches || [])[0];
    var has = !!(m && m.trajectory && m.entries);
    /* no stale match on screen: an illegal muscle's view is empty */
    ['anim-wrap', 'charts'].forEach(function (id) { $(id).hidden = !has; });
    document.querySelector('#match-sec .controls').hidden = !has;
    if (!has) {
      $('info').textContent = a.valid ? 'no opponent to play' : 'No match: the muscle breaks a rule (an illegal entry does not play). Fix what is red and the match comes back.';
      return;
    }
    var t = m.trajectory;
    D.entries = m.entries;
    D.matches = [{ left: 0, right: 1, t: t.t, x: t.x, a: t.a, l: t.l, f: t.f, x1_mm: m.x1_mm,
                   label: 'you vs ' + m.opponent, winner: m.won ? 0 : 1, tiebreak: m.tiebreak, ok: m.ok }];
    if (!viewer) viewer = TowViewer.create(D, { select: 'viewer-sel', charts: 'charts', anim: 'anim', time: 'time', play: 'play', info: 'info', zoom: 'zoom' });
    viewer.show(0);
  }

  function render(a) {
    answer = a;
    if (a.text !== undefined && a.text !== null) S.pendingText = a.text;
    var v = $('verdict');
    v.textContent = !a.readable ? 'UNREADABLE' : a.valid ? 'legal' : 'ILLEGAL';
    v.className = 'verdict ' + (a.valid ? 'legal' : 'illegal');
    if (!S.cur && a.design && a.design.length) {
      S.cur = {}; S.keys = [];
      a.design.forEach(function (d) { S.cur[d.key] = d.value; S.keys.push(d.key); });
      S.exc = a.excitation ? { format: a.excitation.format, points: a.excitation.points } : null;
      $('exc-format').value = S.exc ? S.exc.format : 'step_function';
      buildRows(a.design);
      commit();
    }
    var lp = $('load-problems');
    if (!S.cur && (!a.design || !a.design.length)) {
      lp.hidden = false;
      lp.textContent = 'This file cannot be edited here: ' + (a.violations || []).map(function (x) { return (x.line ? 'line ' + x.line + ': ' : '') + x.message; }).join('; ');
    } else { lp.hidden = true; }
    if (S.cur) updateRows(a);
    updateDerived(a);
    if (!dragging) drawExcitation();
    updateExcBar(a);
    updateMargins(a);
    updateMatch(a);
    document.body.setAttribute('data-valid', a.valid ? '1' : '0');
  }

  /* ---- Save, save as, OpenSim ---- */

  function save(as) {
    if (mode === 'serve') return submit();
    var extra = as ? { as: as } : {};
    status('saving…');
    fetch('api/save', { method: 'POST', body: form(extra), headers: headers() })
      .then(function (r) { return r.json().then(function (j) { return { ok: r.ok, j: j }; }); })
      .then(function (res) {
        if (!res.ok) { status(res.j.error || 'not saved', true); return; }
        if (!as) S.text = res.j.text;      /* the file as written is the new base */
        status('saved ' + res.j.saved + (res.j.unchanged ? ' (unchanged)' : '') + (res.j.backup ? '; the previous version is kept as ' + res.j.backup : ''));
        document.body.setAttribute('data-saved', res.j.saved);
      })
      .catch(function (e) { status('not saved: ' + e.message, true); });
  }
  function submit() {
    /* the text of the last change must be back from the server first */
    if (inflight || pending) { status('waiting for the last change…'); setTimeout(submit, 100); return; }
    status('submitting…');
    fetch('api/submit', { method: 'POST', body: (function () {
      var f = new FormData();
      var text = S.pendingText !== undefined ? S.pendingText : S.text;
      f.append('file', new Blob([text], { type: 'text/plain' }), 'entry.msl');
      return f;
    })(), headers: headers() })
      .then(function (r) { return r.json().then(function (j) { return { ok: r.ok, j: j }; }); })
      .then(function (res) {
        if (!res.ok) { status(res.j.error || 'not submitted', true); return; }
        status(res.j.stored ? (res.j.unchanged ? 'already your current entry' : 'submitted: it is your current entry now') : 'not stored: the entry breaks a rule', !res.j.stored);
        document.body.setAttribute('data-saved', res.j.stored ? 'stored' : 'refused');
      })
      .catch(function (e) { status('not submitted: ' + e.message, true); });
  }
  function osim() {
    fetch('api/osim', { method: 'POST', body: form({}), headers: headers() })
      .then(function (r) {
        if (!r.ok) return r.json().then(function (j) { status(j.error || 'no model', true); });
        return r.blob().then(function (b) {
          var a = document.createElement('a');
          a.href = URL.createObjectURL(b); a.download = 'tug_of_war.osim';
          document.body.appendChild(a); a.click(); document.body.removeChild(a);
          status('OpenSim model downloaded (tug_of_war.osim)');
        });
      })
      .catch(function (e) { status('no model: ' + e.message, true); });
  }

  function start() {
    setupExcitation();
    $('undo').addEventListener('click', function () { if (hIndex > 0) restore(hIndex - 1); });
    $('redo').addEventListener('click', function () { if (hIndex < history.length - 1) restore(hIndex + 1); });
    document.addEventListener('keydown', function (e) {
      if (!(e.ctrlKey || e.metaKey) || e.target.tagName === 'INPUT') return;
      if (e.key === 'z' && hIndex > 0) { e.preventDefault(); restore(hIndex - 1); }
      if (e.key === 'y' && hIndex < history.length - 1) { e.preventDefault(); restore(hIndex + 1); }
    });
    $('save').addEventListener('click', function () { save(''); });
    $('saveas').addEventListener('click', function () {
      var n = $('saveas-name').value.trim();
      if (!n) { status('type a file name for save as (it is written beside this file)', true); return; }
      save(n);
    });
    $('osim').addEventListener('click', osim);
    $('opponent').addEventListener('change', function () { chooseOpponent(+$('opponent').value); });
    if (mode === 'serve') {
      $('save').textContent = 'submit';
      $('saveas').hidden = true; $('saveas-name').hidden = true; $('osim').hidden = true;
      var m = /(?:^|[#&])token=([A-Za-z0-9._~-]+)/.exec(location.hash);
      token = m ? m[1] : (sessionStorage.getItem('tow-token') || '');
      if (m) window.history.replaceState(null, '', location.pathname);  /* not left in the address bar */
      if (!token) {
        $('token-box').hidden = false;
        $('token-box').addEventListener('submit', function (e) {
          e.preventDefault();
          token = $('token').value.trim();
          if (!token) return;
          $('token-box').hidden = true;
          load();
        });
        return;
      }
    }
    load();
  }

  function load() {
    if (mode === 'serve' && token) sessionStorage.setItem('tow-token', token);
    fetch('api/start', { headers: headers() })
      .then(function (r) { return r.json().then(function (j) { return { ok: r.ok, j: j }; }); })
      .then(function (res) {
        if (!res.ok) {
          status(res.j.error || 'the editor cannot start', true);
          if (mode === 'serve' && res.j.status === 401) { sessionStorage.removeItem('tow-token'); $('token-box').hidden = false; }
          return;
        }
        S.text = res.j.text; S.file = res.j.file; S.opponents = res.j.opponents;
        $('file').textContent = res.j.file;
        var sel = $('opponent');
        while (sel.firstChild) sel.removeChild(sel.firstChild);
        S.opponents.forEach(function (name, i) { var o = el('option', '', sel, name); o.value = String(i); });
        pending = true; send();
      })
      .catch(function (e) { status('the editor cannot reach its server: ' + e.message, true); });
  }

  document.addEventListener('DOMContentLoaded', start);
  return { state: function () { return S; }, answer: function () { return answer; } };
})();
