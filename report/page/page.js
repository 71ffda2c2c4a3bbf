/* page.js - wires the page together: the match viewer (viewer.js), the
 * bracket's path highlighting, the entry reports' charts (entry.js), the
 * league heat map. Runs last; sets data-ready on <body> when done (the
 * browser tests wait for it). */
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('tow-data').textContent);
  var viewer = null;
  if (document.getElementById('viewer') && D.matches.length)
    viewer = TowViewer.create(D, { select: 'match-select', charts: 'charts', anim: 'anim', time: 'time',
                                   play: 'play', info: 'match-info', zoom: 'zoom',
                                   gear: document.getElementById('gear') ? 'gear' : null });
  function showMatch(i, scroll) {
    if (!viewer) return;
    viewer.show(i);
    if (scroll) document.getElementById('viewer').scrollIntoView();
  }
  document.querySelectorAll('[data-match]').forEach(function (e) {
    e.addEventListener('click', function (ev) {
      ev.preventDefault();
      showMatch(+e.getAttribute('data-match'), true);
    });
  });

  /* Names too long for their box lose their middle, not their end:
   * "student_035" and "student_036" stay apart as "stud\u2026035" and
   * "stud\u2026036" (CSS alone would cut both to "student_0\u2026"). The full
   * name is the slot's tooltip. Measured with a canvas: no layout per try. */
  (function () {
    var ctx = document.createElement('canvas').getContext('2d');
    document.querySelectorAll('#bracket .slot .nm').forEach(function (nm) {
      var text = nm.textContent, avail = nm.clientWidth - 1;
      if (!(avail > 0)) return;
      ctx.font = getComputedStyle(nm).font;
      if (ctx.measureText(text).width <= avail) return;
      var lo = 1, hi = text.length - 1, best = text.slice(0, 1) + '\u2026';
      while (lo <= hi) {
        var k = (lo + hi) >> 1, head = Math.ceil(k / 2), cand = text.slice(0, head) + '\u2026' + text.slice(text.length - (k - head));
        if (ctx.measureText(cand).width <= avail) { best = cand; lo = k + 1; } else hi = k - 1;
      }
      nm.textContent = best;
    });
  })();

  /* An entrant's path through the bracket: every slot, connector and the
   * champion box that carry its id light up, and a line says where it went. */
  var info = document.getElementById('path-info'), lit = [];
  var byId = {};
  D.entries.forEach(function (e) { byId[e.id] = e; });
  function highlight(id) {
    lit.forEach(function (n) { n.classList.remove('hl'); });
    lit = [];
    if (!id) { if (info) info.textContent = ''; return; }
    document.querySelectorAll('[data-entry]').forEach(function (n) {
      if (n.getAttribute('data-entry') === id) { n.classList.add('hl'); lit.push(n); }
    });
    if (info && byId[id]) info.textContent = id + ': ' + byId[id].path;
  }
  var pinned = null;
  var dragged = false;   /* a pan that ended on a slot is not a click */
  document.querySelectorAll('#bracket .slot[data-entry], #entrants tr[data-entry]').forEach(function (n) {
    var id = n.getAttribute('data-entry');
    n.addEventListener('mouseenter', function () { if (!pinned) highlight(id); });
    n.addEventListener('mouseleave', function () { if (!pinned) highlight(null); });
    n.addEventListener('click', function (ev) {
      ev.stopPropagation();
      if (dragged) return;
      pinned = pinned === id ? null : id;
      highlight(pinned);
      if (n.closest('.match')) showMatch(+n.closest('.match').getAttribute('data-match'), false);
    });
  });

  /* Pan and zoom of the bracket: #bracket is scaled, #bracket-sizer takes
   * the scaled size so the wrap's scroll bars are right; drag pans, Ctrl +
   * wheel zooms about the pointer, keys + - 0 1 and the arrows work when
   * the wrap has the focus. The zoom starts at full size, or at the width
   * of the window when that shrinks the bracket by less than a quarter. */
  var wrap = document.getElementById('bracket-wrap'), bracket = document.getElementById('bracket');
  var sizer = document.getElementById('bracket-sizer'), zoomLevel = 1;
  var bw = bracket ? bracket.offsetWidth : 0, bh = bracket ? bracket.offsetHeight : 0;
  function setZoom(z, cx, cy) {
    if (!wrap) return;
    z = Math.max(0.1, Math.min(2, z));
    if (cx === undefined) { cx = wrap.clientWidth / 2; cy = wrap.clientHeight / 2; }
    var px = (wrap.scrollLeft + cx) / zoomLevel, py = (wrap.scrollTop + cy) / zoomLevel;
    zoomLevel = z;
    bracket.style.transform = z === 1 ? '' : 'scale(' + z + ')';
    sizer.style.width = Math.ceil(bw * z) + 'px';
    sizer.style.height = Math.ceil(bh * z) + 'px';
    wrap.scrollLeft = px * z - cx;
    wrap.scrollTop = py * z - cy;
    document.getElementById('bz-level').textContent = Math.round(100 * z) + '%';
  }
  function fitZoom() { return Math.min(1, (wrap.clientWidth - 2) / bw, (wrap.clientHeight - 2) / bh); }
  /* Bring a bracket element to the middle of the wrap. */
  function reveal(node) {
    if (!wrap || !node) return;
    var x = 0, y = 0, n = node;
    while (n && n !== bracket) { x += n.offsetLeft; y += n.offsetTop; n = n.offsetParent; }
    wrap.scrollLeft = (x + node.offsetWidth / 2) * zoomLevel - wrap.clientWidth / 2;
    wrap.scrollTop = (y + node.offsetHeight / 2) * zoomLevel - wrap.clientHeight / 2;
    var r = wrap.getBoundingClientRect();
    if (r.top < 0 || r.bottom > window.innerHeight) wrap.scrollIntoView({ block: 'nearest' });
  }
  if (wrap && bw > 0) {
    sizer.style.width = bw + 'px'; sizer.style.height = bh + 'px';
    var fitW = (wrap.clientWidth - 2) / bw;
    if (fitW < 1 && fitW >= 0.75) setZoom(fitW, 0, 0);
    document.getElementById('bz-in').addEventListener('click', function () { setZoom(zoomLevel * 1.25); });
    document.getElementById('bz-out').addEventListener('click', function () { setZoom(zoomLevel / 1.25); });
    document.getElementById('bz-fit').addEventListener('click', function () { setZoom(fitZoom(), 0, 0); wrap.scrollLeft = 0; wrap.scrollTop = 0; });
    document.getElementById('bz-one').addEventListener('click', function () { setZoom(1); });
    document.getElementById('bz-final').addEventListener('click', function () { if (zoomLevel < 0.6) setZoom(1); reveal(document.getElementById('champion-box')); });
    wrap.addEventListener('wheel', function (ev) {
      if (!ev.ctrlKey) return;
      ev.preventDefault();
      var r = wrap.getBoundingClientRect();
      setZoom(zoomLevel * (ev.deltaY < 0 ? 1.15 : 1 / 1.15), ev.clientX - r.left, ev.clientY - r.top);
    }, { passive: false });
    wrap.addEventListener('keydown', function (ev) {
      var k = ev.key;
      if (k === '+' || k === '=') setZoom(zoomLevel * 1.25);
      else if (k === '-') setZoom(zoomLevel / 1.25);
      else if (k === '0') document.getElementById('bz-fit').click();
      else if (k === '1') setZoom(1);
      else if (k === 'ArrowLeft') wrap.scrollLeft -= 80;
      else if (k === 'ArrowRight') wrap.scrollLeft += 80;
      else if (k === 'ArrowUp') wrap.scrollTop -= 80;
      else if (k === 'ArrowDown') wrap.scrollTop += 80;
      else return;
      ev.preventDefault();
    });
    var drag = null;
    wrap.addEventListener('pointerdown', function (ev) {
      if (ev.button !== 0) return;
      drag = { x: ev.clientX, y: ev.clientY, l: wrap.scrollLeft, t: wrap.scrollTop, moved: false };
      dragged = false;
    });
    window.addEventListener('pointermove', function (ev) {
      if (!drag) return;
      var dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
      if (!drag.moved && Math.abs(dx) + Math.abs(dy) < 5) return;
      drag.moved = true; dragged = true;
      wrap.classList.add('panning');
      wrap.scrollLeft = drag.l - dx; wrap.scrollTop = drag.t - dy;
    });
    window.addEventListener('pointerup', function () {
      if (drag && drag.moved) setTimeout(function () { dragged = false; }, 0);
      drag = null; wrap.classList.remove('panning');
    });
    wrap.addEventListener('click', function (ev) { if (dragged) { ev.stopPropagation(); ev.preventDefault(); } }, true);
    /* The round headings stay at the top of the wrap while it pans down
     * (a side of 512 entrants is 7,000 px tall). */
    var heads = Array.from(bracket.querySelectorAll('.rhead'));
    wrap.addEventListener('scroll', function () {
      var y = Math.max(0, wrap.scrollTop / zoomLevel);
      heads.forEach(function (hd) { hd.style.transform = y ? 'translateY(' + y + 'px)' : ''; });
    });
    document.querySelectorAll('a[href="#champion-box"]').forEach(function (a) {
      a.addEventListener('click', function (ev) { ev.preventDefault(); document.getElementById('bz-final').click(); });
    });
  }

  /* Find an entrant: an exact name, or the one name that contains what was
   * typed; lights its path and brings its last box into view. */
  var find = document.getElementById('find-entrant'), findInfo = document.getElementById('find-info');
  function findEntrant() {
    var q = find.value.trim(), hit = null;
    findInfo.classList.remove('bad');
    if (!q) { findInfo.textContent = ''; pinned = null; highlight(null); return; }
    if (byId[q]) hit = q;
    else {
      var low = q.toLowerCase(), cands = D.entries.filter(function (e) { return e.id.toLowerCase().indexOf(low) >= 0; });
      if (cands.length === 1) hit = cands[0].id;
      else { findInfo.textContent = cands.length ? cands.length + ' names contain "' + q + '"' : 'no entrant is called "' + q + '"'; findInfo.classList.toggle('bad', !cands.length); return; }
    }
    pinned = hit;
    highlight(hit);
    var boxes = Array.from(bracket.querySelectorAll('.slot.hl, .champ .hl'));
    findInfo.textContent = hit + ': ' + boxes.length + ' place' + (boxes.length === 1 ? '' : 's') + ' in the bracket';
    var last = boxes.filter(function (n) { return n.getAttribute('data-round') === 'champion'; })[0] || boxes[boxes.length - 1];
    if (last && last.getAttribute('data-round') !== 'champion') {
      var maxR = 0;
      boxes.forEach(function (n) { var r = +n.getAttribute('data-round'); if (r >= maxR) { maxR = r; last = n; } });
    }
    if (zoomLevel < 0.6) setZoom(1);
    reveal(last && last.closest('.match, .leaf, .champ'));
  }
  if (find && bracket) {
    find.addEventListener('input', findEntrant);
    find.addEventListener('change', findEntrant);
  }

  /* The compact heat map of a large league: one block per match on a
   * canvas, rows and columns in rank order, the colour clipped at the scale
   * printed above it; hover names the pair and the margin, a click opens
   * the match in the viewer. */
  (function () {
    var cv = document.getElementById('heatmap-canvas'), H = D.heat;
    if (!cv || !H) return;
    var n = H.order.length, M = 34;                       /* margin for the rank numbers, px */
    var avail = Math.max(200, cv.parentNode.clientWidth - M - 4);
    var px = Math.max(3, Math.min(12, Math.floor(avail / n)));
    var dpr = window.devicePixelRatio || 1, size = M + n * px;
    cv.width = Math.round(size * dpr); cv.height = Math.round(size * dpr);
    cv.style.width = size + 'px'; cv.style.height = size + 'px';
    var g = cv.getContext('2d');
    g.scale(dpr, dpr);
    g.fillStyle = '#fff'; g.fillRect(0, 0, size, size);
    function colour(v) {
      var u = H.scale_mm > 0 ? v / H.scale_mm : 0;
      u = Math.max(-1, Math.min(1, isFinite(u) ? u : 0));
      var f = Math.round(255 * (1 - Math.abs(u)));
      return u >= 0 ? 'rgb(' + f + ',255,' + f + ')' : 'rgb(255,' + f + ',' + f + ')';
    }
    for (var a = 0; a < n; a++)
      for (var c = 0; c < n; c++) {
        var v = H.pull_mm[a * n + c];
        g.fillStyle = v === null ? '#ddd' : colour(v);
        g.fillRect(M + c * px, M + a * px, px, px);
      }
    g.fillStyle = '#444'; g.font = '10px sans-serif'; g.textAlign = 'center';
    var every = n > 100 ? 20 : 10;
    for (var r = 0; r < n; r += every) {
      g.fillText(String(H.rank[r]), M + r * px + px / 2, M - 4);
      g.save(); g.textAlign = 'right'; g.fillText(String(H.rank[r]), M - 3, M + r * px + px / 2 + 3); g.restore();
    }
    g.save(); g.textAlign = 'left'; g.fillText('rank', 1, 10); g.restore();
    var heatInfo = document.getElementById('heat-info');
    function at(ev) {
      var b = cv.getBoundingClientRect();
      var col = Math.floor((ev.clientX - b.left - M) / px), row = Math.floor((ev.clientY - b.top - M) / px);
      return row >= 0 && col >= 0 && row < n && col < n && row !== col ? [row, col] : null;
    }
    function matchOf(i, j) { var lo = Math.min(i, j), hi = Math.max(i, j); return lo * (2 * n - lo - 1) / 2 + (hi - lo - 1); }
    cv.addEventListener('mousemove', function (ev) {
      var p = at(ev);
      if (!p) return;
      var A = D.entries[H.order[p[0]]].id, B = D.entries[H.order[p[1]]].id, v = H.pull_mm[p[0] * n + p[1]];
      heatInfo.textContent = 'rank ' + H.rank[p[0]] + ' ' + A + ' against rank ' + H.rank[p[1]] + ' ' + B + ': ' +
        (v > 0 ? '+' : '') + v.toFixed(3) + ' mm toward ' + A + (v > 0 ? ' (' + A + ' won)' : v < 0 ? ' (' + B + ' won)' : ' (tie band)');
    });
    cv.addEventListener('click', function (ev) {
      var p = at(ev);
      if (p) showMatch(matchOf(H.order[p[0]], H.order[p[1]]), true);
    });
  })();

  /* Entry reports draw their charts when opened (a class of 128 would
   * otherwise draw 600 charts at load). */
  document.querySelectorAll('details.entry').forEach(function (d) {
    var i = +d.getAttribute('data-index');
    function go() { if (d.open) TowEntry.draw(d.querySelector('.charts'), D.entries[i]); }
    d.addEventListener('toggle', go);
    go();
  });
  /* Figures of the lab-report draft: drawn at once (the PDF is printed
   * from the page as loaded). */
  document.querySelectorAll('.charts[data-entry-index]').forEach(function (c) {
    TowEntry.draw(c, D.entries[+c.getAttribute('data-entry-index')]);
  });
  document.querySelectorAll('.charts[data-match-index]').forEach(function (c) {
    var m = D.matches[+c.getAttribute('data-match-index')];
    if (m && m.t && m.t.length) TowViewer.charts(c, D, m, false);
  });
  if (location.hash) {
    var target = document.getElementById(location.hash.slice(1));
    if (target && target.tagName === 'DETAILS') target.open = true;
  }
  if (viewer) showMatch(D.kind === 'view' ? 0 : D.matches.length - 1, false);
  /* Class mode (present.js): index.html#present. */
  if (window.TowPresent && document.getElementById('bracket')) TowPresent.init(D);
  document.body.setAttribute('data-ready', '1');
})();
