/* present.js - class mode: index.html#present turns the tournament page
 * into a presentation for a projector, the same offline page.
 *
 * Round by round, match by match: a title slide per round, then each match
 * with both names, its animation (played at once) and the two excitations;
 * the result shows when the animation ends, and the bracket beside it fills
 * in as the class goes: the tree drawn from the page data (who won each
 * match says which match fed which slot), every slot whose match was shown
 * holding its winner, the rest blank. It is zoomed to the current match's
 * round and the rounds after it, as many of its matches as the window holds
 * in readable type; below it a map of the whole tree marks the matches
 * decided so far and the zoomed part. The last slide is the podium. Keys: space or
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

  var NS = 'http://www.w3.org/2000/svg';
  function svgEl(tag, cls, parent, attrs, text) {
    var e = document.createElementNS(NS, tag);
    if (cls) e.setAttribute('class', cls);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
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

    /* The round's name as the page and the text name it (tow_report_round_name). */
    function roundName(r) { return D.round_names[r - 1]; }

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
        els.media = h('div', 'pr-media', els.stage);
        var animBox = h('div', 'pr-anim', els.media);
        var svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
        svg.id = 'pr-anim'; svg.setAttribute('viewBox', '0 0 720 250');
        animBox.appendChild(svg);
        els.charts = h('div', 'pr-charts', els.media); els.charts.id = 'pr-charts';
        els.grid = h('div', 'pr-tree', els.stage);
        els.gridHead = h('div', 'pr-tree-head', els.grid);
        els.zoom = svgEl('svg', 'pr-bracket', els.grid);
        els.map = svgEl('svg', 'pr-map', els.grid);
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

    /* The bracket's tree from the page data: pos[r][p] is the match at
     * position p of round r (top to bottom, -1 where a bye left it empty),
     * found from the Final back: a slot's entrant came from the match of the
     * round before that this entrant won, or from the draw. */
    var pos = null, feed = {};
    function tree() {
      if (pos) return;
      var R = D.rounds, won = {};
      pos = [];
      for (var r = 0; r <= R; r++) { pos.push([]); won[r] = {}; }
      D.matches.forEach(function (m, i) { won[m.round][m.winner] = i; });
      function place(i, r, p) {
        pos[r][p] = i;
        var m = D.matches[i];
        [m.left, m.right].forEach(function (e, side) {
          var c = r > 1 ? won[r - 1][e] : undefined;
          feed[i + ':' + side] = c === undefined ? -1 : c;
          if (c !== undefined) place(c, r - 1, 2 * p + side);
          else for (var q = r - 1, w = 1; q >= 1; q--, w *= 2)
            for (var z = 0; z < w; z++) pos[q][(2 * p + side) * w + z] = -1;
        });
      }
      place(D.matches.length - 1, R, 0);
    }

    /* A name cut in its middle to fit px (the page's rule: "stud\u2026035"). */
    var ctx = document.createElement('canvas').getContext('2d');
    function fit(text, px) {
      if (ctx.measureText(text).width <= px) return text;
      var lo = 1, hi = text.length - 1, best = text.slice(0, 1) + '\u2026';
      while (lo <= hi) {
        var k = (lo + hi) >> 1, head = Math.ceil(k / 2), cand = text.slice(0, head) + '\u2026' + text.slice(text.length - (k - head));
        if (ctx.measureText(cand).width <= px) { best = cand; lo = k + 1; } else hi = k - 1;
      }
      return best;
    }

    /* The bracket beside the match (or filling a round's title slide):
     * columns from the slide's round to the champion, as many as the width
     * holds; the block of the round's matches around the current one that
     * the height holds (even and aligned, so the next round's boxes sit
     * between their two feeders); the map of the whole tree below. */
    function grid(s) {
      tree();
      var R = D.rounds, Z = els.zoom, M = els.map;
      while (Z.firstChild) Z.removeChild(Z.firstChild);
      while (M.firstChild) M.removeChild(M.firstChild);
      var ms = s.matches;
      els.gridHead.textContent = roundName(s.round) + ': ' + ms.filter(function (i) { return revealed[i]; }).length + ' of ' + ms.length + ' played';
      var f = Math.max(18, Math.round(innerHeight * 0.027));
      var lh = Math.round(f * 1.3), gap = Math.round(lh * 0.5), unit = 2 * lh + gap, pad = Math.round(f * 0.3);
      var W = els.grid.clientWidth, conn = Math.round(f * 1.2);
      /* A match's slide starts at its round; a round's title slide also
       * shows the rounds before it that still fit, up to the champion. */
      var c0 = s.kind === 'match' ? s.round
             : Math.max(1, Math.min(s.round, R + 2 - Math.max(2, Math.floor((W + conn) / (8 * f + conn)))));
      var focus = s.kind === 'match' ? pos[c0].indexOf(s.match) : 0;
      ctx.font = 'bold ' + f + 'px sans-serif';
      var longest = 0;
      D.entries.forEach(function (e) { longest = Math.max(longest, ctx.measureText(e.id).width); });
      /* as many columns as hold 8 em each, the round and the next at least */
      var k = Math.max(2, Math.min(R - c0 + 2, Math.floor((W + conn) / (8 * f + conn))));
      var boxW = Math.min(Math.ceil(longest) + 2 * pad + 2, Math.max(6 * f, Math.floor((W - (k - 1) * conn) / k)));
      var cols = Math.max(1, Math.min(R - c0 + 2, Math.floor((W + conn) / (boxW + conn) + 1e-6)));
      /* The map of the whole tree, unless the zoom already shows it all. */
      var n0 = pos[c0].length, whole = c0 === 1 && cols >= R + 1;
      var mapH = 0;
      var Hall = els.grid.clientHeight - els.gridHead.offsetHeight - 4;
      var fitRows = Math.max(1, Math.floor((Hall + gap) / unit));
      if (!(whole && fitRows >= n0)) { mapH = Math.round(Math.min(130, Math.max(70, Hall * 0.2))); whole = false; }
      var Hz = Hall - (mapH ? mapH + 12 : 0);   /* the map's margin and border */
      /* an even block, so each match of the next round has both feeders */
      var rows = Math.min(n0, Math.max(1, Math.floor((Hz + gap) / unit)));
      if (rows > 1 && rows % 2) rows--;
      /* page by page (the view stays still for a few matches), the last
       * page ending with the round */
      var w0 = Math.max(0, Math.min(Math.floor(Math.max(0, focus) / rows) * rows, n0 - rows));
      Z.setAttribute('width', String(W)); Z.setAttribute('height', String(Math.max(0, Hz)));
      Z.style.fontSize = f + 'px';
      var colX = function (c) { return (c - c0) * (boxW + conn); };
      /* y of the centre of match p of round c in px; null outside the
       * window or cut by it (a match of a later round that spans the whole
       * window sits in its middle). */
      function yOf(c, p) {
        var span = Math.pow(2, c - c0), lo = p * span, hi = lo + span;
        if (hi <= w0 || lo >= w0 + rows) return null;
        if ((lo < w0 || hi > w0 + rows) && !(lo <= w0 && hi >= w0 + rows)) return null;   /* cut by the window */
        var mid = (Math.max(lo, w0) + Math.min(hi, w0 + rows)) / 2 - w0;
        return mid * unit - gap / 2 + 4;
      }
      function slot(x, y, entry, from, cls) {
        var g = svgEl('g', 'pr-slot ' + cls, Z);
        if (from >= 0) g.setAttribute('data-from', String(from));
        svgEl('rect', '', g, { x: x, y: y, width: boxW, height: lh, rx: 3 });
        var shown = entry >= 0 ? D.entries[entry].id : '';
        if (shown) {
          g.setAttribute('data-entry', shown);
          svgEl('title', '', g, {}, shown);
          ctx.font = (cls.indexOf('win') >= 0 || cls.indexOf('champ') >= 0 ? 'bold ' : '') + f + 'px sans-serif';
          svgEl('text', '', g, { x: x + pad, y: y + lh / 2, 'dominant-baseline': 'central' }, fit(shown, boxW - 2 * pad));
        }
      }
      function link(x1, y1, x2, y2, done) {
        var xm = x1 + conn / 2;
        svgEl('path', 'pr-link' + (done ? ' done' : ''), Z, { d: 'M' + x1 + ' ' + y1 + 'H' + xm + 'V' + y2 + 'H' + x2 });
      }
      for (var c = c0; c < c0 + cols && c <= R + 1; c++) {
        var x = colX(c);
        if (c === R + 1) {   /* the champion's box */
          var fin = pos[R][0], yc = yOf(R, 0);
          if (yc === null) continue;
          slot(x, yc - lh / 2, revealed[fin] ? D.matches[fin].winner : -1, fin, 'champ' + (revealed[fin] ? ' won' : ' open'));
          continue;
        }
        pos[c].forEach(function (i, p) {
          var y = yOf(c, p);
          if (y === null || i < 0) return;
          var m = D.matches[i], done = revealed[i];
          if (s.kind === 'match' && i === s.match)
            svgEl('rect', 'pr-now', Z, { x: x - 3, y: y - lh - 3, width: boxW + 6, height: 2 * lh + 6, rx: 5 });
          [m.left, m.right].forEach(function (e, side) {
            var from = feed[i + ':' + side], known = from < 0 || revealed[from];
            var cls = from < 0 ? 'draw' : known ? 'won' : 'open';
            if (done && known) cls += e === m.winner ? ' win' : ' lost';
            if (from >= 0 && s.kind === 'match' && from === s.match && known) cls += ' new';
            slot(x, y - lh + side * lh, known ? e : -1, from, cls);
          });
          /* to the slot this match's winner takes */
          if (c + 1 < c0 + cols && c <= R) {
            var yp = c === R ? yOf(R, 0) : yOf(c + 1, p >> 1);
            if (yp !== null) link(x + boxW, y, colX(c + 1), c === R ? yp : yp - lh / 2 + (p & 1 ? lh : 0), done);
          }
        });
      }
      /* The map: every match a short line at its place in the whole tree,
       * green once decided, the current one marked, the zoom framed; hidden
       * when the zoom shows the whole tree. */
      M.style.display = mapH ? '' : 'none';   /* drawn all the same: it is the record */
      if (!mapH) mapH = 100;
      M.setAttribute('width', String(W)); M.setAttribute('height', String(mapH));
      var n1 = pos[1].length, mx = (W - 4) / (R + 1), my = (mapH - 4) / n1;
      function mY(c, p) { var span = Math.pow(2, c - 1); return 2 + (p * span + span / 2) * my; }
      for (c = 1; c <= R; c++) pos[c].forEach(function (i, p) {
        if (i < 0) return;
        var y = mY(c, p), x = 2 + (c - 1) * mx;
        var l = svgEl('line', 'pr-map-m' + (revealed[i] ? ' done' : '') + (i === s.match ? ' now' : ''), M,
                      { x1: x, y1: y, x2: x + mx * 0.8, y2: y });
        l.setAttribute('data-from', String(i));
      });
      var span0 = Math.pow(2, c0 - 1);
      svgEl('rect', 'pr-map-zoom', M, { x: 1 + (c0 - 1) * mx, y: 2 + w0 * span0 * my - 1, width: Math.min(cols, R + 2 - c0) * mx,
                                        height: rows * span0 * my + 2 });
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
        name(els.left, D.entries[m.left].id);
        name(els.right, D.entries[m.right].id);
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

    /* A name that may wrap after its underscores and dashes (a <wbr>,
     * so its text stays the name), not in the middle of a word. */
    function name(el, id) {
      el.textContent = '';
      id.split(/(?<=[_\-])/).forEach(function (part, i) {
        if (i) el.appendChild(document.createElement('wbr'));
        el.appendChild(document.createTextNode(part));
      });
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
