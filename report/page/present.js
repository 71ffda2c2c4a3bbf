/* present.js - class mode: index.html#present turns the tournament page
 * into a presentation for a projector, the same offline page.
 *
 * Round by round, match by match: a title slide per round, then each match
 * with both names, its animation (played at once) and the two excitations;
 * the result shows when the animation ends, and the round's grid beside it
 * fills in as the class goes. The last slide is the podium. Keys: space or
 * the right arrow next, b or the left arrow back, r replay, f full screen,
 * Esc leaves. Large type (sized from the window's height), so the back row
 * of a room reads it at 1024x768. Built with textContent only; the match
 * viewer is viewer.js's (a second instance, on its own elements). The
 * overlay says where it is (data-kind, data-match, data-round), for the
 * browser tests. */
var TowPresent = (function () {
  'use strict';

  function h(tag, cls, parent, text) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  function init(D) {
    if (D.kind !== 'tournament' || !D.matches.length) return;
    var root = null, slides = [], at = 0, viewer = null, els = {}, revealed = {}, poll = null;

    /* The slides: per round a title, then its matches in bracket order;
     * then the podium. */
    function build() {
      var R = D.rounds;
      for (var r = 1; r <= R; r++) {
        var ms = [];
        D.matches.forEach(function (m, i) { if (m.round === r) ms.push(i); });
        if (!ms.length) continue;
        slides.push({ kind: 'round', round: r, matches: ms });
        ms.forEach(function (i, k) { slides.push({ kind: 'match', round: r, match: i, k: k, of: ms.length, matches: ms }); });
      }
      slides.push({ kind: 'podium' });
    }

    function roundName(r) {
      var R = D.rounds;
      return r === R ? 'Final' : r === R - 1 ? 'Semifinals' : r === R - 2 ? 'Quarterfinals' : 'Round ' + r;
    }

    function open() {
      if (!root) {
        build();
        root = h('div', 'present', document.body);
        root.id = 'present';
        root.setAttribute('tabindex', '-1');
        els.head = h('div', 'pr-head', root);
        els.where = h('span', 'pr-where', els.head);
        h('span', 'pr-keys', els.head, 'space: next \u00b7 b: back \u00b7 r: replay \u00b7 f: full screen \u00b7 Esc: leave');
        els.title = h('div', 'pr-title', root);
        els.names = h('div', 'pr-names', root);
        els.left = h('div', 'pr-left', els.names);
        els.vs = h('div', 'pr-vs', els.names, 'vs');
        els.right = h('div', 'pr-right', els.names);
        els.stage = h('div', 'pr-stage', root);
        var animBox = h('div', 'pr-anim', els.stage);
        var svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
        svg.id = 'pr-anim'; svg.setAttribute('viewBox', '0 0 720 250');
        animBox.appendChild(svg);
        els.lower = h('div', 'pr-lower', els.stage);
        els.charts = h('div', 'pr-charts', els.lower); els.charts.id = 'pr-charts';
        els.grid = h('div', 'pr-grid', els.lower);
        els.result = h('div', 'pr-result', root);
        els.podium = h('div', 'pr-podium', root);
        /* The viewer's controls, hidden: class mode drives them. */
        var hidden = h('div', 'pr-hidden', root);
        var sel = h('select', '', hidden); sel.id = 'pr-select';
        D.matches.forEach(function (m, i) { var o = h('option', '', sel, m.label); o.value = String(i); });
        var zoom = h('select', '', hidden); zoom.id = 'pr-zoom';
        var o = h('option', '', zoom, 'auto'); o.value = 'auto';
        var time = h('input', '', hidden); time.id = 'pr-time'; time.type = 'range'; time.min = '0'; time.max = '0';
        var play = h('button', '', hidden, 'play'); play.id = 'pr-play'; play.type = 'button';
        var info = h('p', '', hidden); info.id = 'pr-info';
        viewer = TowViewer.create(D, { select: 'pr-select', charts: 'pr-charts', anim: 'pr-anim', time: 'pr-time',
                                       play: 'pr-play', info: 'pr-info', zoom: 'pr-zoom',
                                       chartOpts: { only: [0], width: 420, height: 190 } });
        document.addEventListener('keydown', key);
      }
      document.body.classList.add('presenting');
      root.style.display = '';
      root.focus();
      go(at);
    }

    function close() {
      if (!root) return;
      if (viewer) viewer.stop();
      clearInterval(poll);
      root.style.display = 'none';
      document.body.classList.remove('presenting');
      if (location.hash === '#present') history.replaceState(null, '', location.pathname + location.search);
    }

    /* The round's grid: one cell per match, its winner once it was shown. */
    function grid(s) {
      while (els.grid.firstChild) els.grid.removeChild(els.grid.firstChild);
      var ms = s.matches;
      els.grid.className = 'pr-grid' + (ms.length > 16 ? ' many' : '') + (ms.length > 48 ? ' lots' : '');
      h('div', 'pr-grid-head', els.grid, roundName(s.round) + ': ' + ms.filter(function (i) { return revealed[i]; }).length + ' of ' + ms.length + ' played');
      var cells = h('div', 'pr-cells', els.grid), cur = null;
      ms.forEach(function (i) {
        var m = D.matches[i], c = h('div', 'pr-cell', cells);
        if (revealed[i]) { c.textContent = D.entries[m.winner].id; c.classList.add('done'); }
        else c.textContent = String(ms.indexOf(i) + 1);
        c.title = m.label + ': ' + D.entries[m.left].id + ' vs ' + D.entries[m.right].id;
        if (s.match === i) { c.classList.add('now'); cur = c; }
      });
      if (cur) cur.scrollIntoView({ block: 'nearest' });
    }

    function reveal(s) {
      var m = D.matches[s.match];
      revealed[s.match] = true;
      els.result.textContent = D.entries[m.winner].id + ' wins: x(1) = ' + m.x1_mm + ' mm' +
        (m.tiebreak !== 'none' ? ' (tie-break: ' + m.tiebreak + ')' : '') + (m.ok === false ? ' (simulation failed)' : '');
      els.result.className = 'pr-result shown ' + (m.winner === m.left ? 'l' : 'r');
      (m.winner === m.left ? els.left : els.right).classList.add('won');
      grid(s);
    }

    function go(i) {
      at = Math.max(0, Math.min(slides.length - 1, i));
      var s = slides[at];
      clearInterval(poll);
      if (viewer) viewer.stop();
      /* Everything before this slide has been shown. */
      for (var j = 0; j < at; j++) if (slides[j].kind === 'match') revealed[slides[j].match] = true;
      for (j = at; j < slides.length; j++) if (slides[j].kind === 'match') delete revealed[slides[j].match];
      root.setAttribute('data-kind', s.kind);
      root.setAttribute('data-slide', String(at));
      root.setAttribute('data-round', s.round ? String(s.round) : '');
      root.setAttribute('data-match', s.kind === 'match' ? String(s.match) : '');
      root.className = 'present ' + s.kind;
      els.left.className = 'pr-left'; els.right.className = 'pr-right';
      els.result.className = 'pr-result'; els.result.textContent = '';
      els.podium.textContent = '';
      els.where.textContent = s.kind === 'podium' ? 'The podium' : roundName(s.round) +
        (s.kind === 'match' ? ' \u00b7 match ' + (s.k + 1) + ' of ' + s.of : '') + ' \u00b7 slide ' + (at + 1) + ' of ' + slides.length;
      if (s.kind === 'round') {
        els.title.textContent = roundName(s.round);
        var byes = s.round === 1 ? D.entries.length - 2 * s.matches.length : 0;
        els.left.textContent = s.matches.length + ' match' + (s.matches.length === 1 ? '' : 'es') +
          (byes > 0 ? '; ' + byes + ' seed' + (byes === 1 ? '' : 's') + ' with a bye' : '');
        els.right.textContent = '';
        grid(s);
      } else if (s.kind === 'match') {
        var m = D.matches[s.match];
        els.title.textContent = m.label;
        els.left.textContent = D.entries[m.left].id;
        els.right.textContent = D.entries[m.right].id;
        /* A long name takes a smaller (still large) size, so it wraps to two
         * lines at most and the animation keeps its room. */
        els.names.classList.toggle('long', Math.max(D.entries[m.left].id.length, D.entries[m.right].id.length) > 16);
        els.left.title = 'muscle 1 (left): ' + D.entries[m.left].id;
        els.right.title = 'muscle 2 (right): ' + D.entries[m.right].id;
        grid(s);
        viewer.show(s.match);
        if (m.t && m.t.length) {
          viewer.play();
          poll = setInterval(function () { if (!viewer.playing()) { clearInterval(poll); reveal(s); } }, 100);
        } else {
          reveal(s);
        }
      } else {
        els.title.textContent = 'The podium';
        els.left.textContent = ''; els.right.textContent = '';
        podium();
      }
    }

    function podium() {
      var fin = D.matches[D.matches.length - 1];
      var champ = D.entries[fin.winner].id, second = D.entries[fin.winner === fin.left ? fin.right : fin.left].id;
      root.setAttribute('data-champion', champ);
      var c = h('div', 'pr-place gold', els.podium);
      h('div', 'pr-label', c, 'Champion');
      h('div', 'pr-name', c, champ);
      var r2 = h('div', 'pr-place', els.podium);
      h('div', 'pr-label', r2, 'Runner-up');
      h('div', 'pr-name', r2, second);
      D.matches.forEach(function (m) {
        if (m.round !== D.rounds - 1) return;
        var p = h('div', 'pr-place', els.podium);
        h('div', 'pr-label', p, 'Semifinalist');
        h('div', 'pr-name', p, D.entries[m.winner === m.left ? m.right : m.left].id);
      });
    }

    function key(ev) {
      if (!root || root.style.display === 'none') return;
      var k = ev.key;
      if (k === ' ' || k === 'ArrowRight' || k === 'PageDown' || k === 'n') go(at + 1);
      else if (k === 'b' || k === 'ArrowLeft' || k === 'PageUp') go(at - 1);
      else if (k === 'r') go(at);
      else if (k === 'Home') go(0);
      else if (k === 'End') go(slides.length - 1);
      else if (k === 'f') {
        if (document.fullscreenElement) document.exitFullscreen();
        else if (document.documentElement.requestFullscreen) document.documentElement.requestFullscreen().catch(function () {});
      } else if (k === 'Escape') close();
      else return;
      ev.preventDefault();
    }

    function fromHash() { if (location.hash === '#present') open(); else close(); }
    window.addEventListener('hashchange', fromHash);
    fromHash();
  }

  return { init: init };
})();
