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
  document.querySelectorAll('#bracket .slot[data-entry], #entrants tr[data-entry]').forEach(function (n) {
    var id = n.getAttribute('data-entry');
    n.addEventListener('mouseenter', function () { if (!pinned) highlight(id); });
    n.addEventListener('mouseleave', function () { if (!pinned) highlight(null); });
    n.addEventListener('click', function (ev) {
      ev.stopPropagation();
      pinned = pinned === id ? null : id;
      highlight(pinned);
      if (n.closest('.match')) showMatch(+n.closest('.match').getAttribute('data-match'), false);
    });
  });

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
  document.body.setAttribute('data-ready', '1');
})();
