#!/usr/bin/env node
/* page_test.cjs - what a person sees on the pages tow writes, checked in
 * headless Chromium (puppeteer-core drives the Debian chromium; nothing is
 * downloaded).
 *
 *   node page_test.cjs PAGE.html [--results results.json] [--widths 1280,800]
 *                     [--screens DIR --name NAME] [--label TEXT]
 *
 * Prints TAP-like lines, "ok NAME" or "not ok NAME: why", one per check:
 *   - the clipping rule: no SVG text leaves its SVG in any view (every
 *     match of the viewer (or --match-limit N of them, spread evenly), every
 *     zoom of the animation, every entry report opened), at each width;
 *   - with --results (a tournament): every entrant is in the bracket once
 *     per round it reached (from results.json, not from the page), one
 *     connector per match and bye, the champion box names the champion,
 *     every name carries its full text as a tooltip, the legend explains
 *     x(1), seeding and the tie-break chain;
 *   - at each width no horizontal page scroll (the bracket and the tables
 *     pan or wrap inside the page), the viewer's markers (x(1)'s circle)
 *     inside their SVG like the texts;
 *   - with --results (a tournament), the bracket: no name cut when its box
 *     could hold it, a name cut the same way in every box (winners and
 *     losers alike), the "find an entrant" box finds every entrant and lights
 *     every box it played in and brings its last box into view, the Final
 *     button brings the champion into view;
 *   - with --results (a league): standings, heat map and entry reports in
 *     rank order, head-to-head only for entries level on points, the colour
 *     scale printed at the 95th percentile of |pull| (computed here), above
 *     40 entries a canvas map that names the pair on hover;
 *   - with --present: class mode (PAGE#present at 1024x768) steps with the
 *     space bar through every match of results.json in order, a title
 *     before each round, back (b) and replay (r) stay in order, the names and
 *     the result are large type that fits the slide, and it ends on the
 *     podium naming the champion.
 * The viewport is 768 px tall at 1024 px (a projector), else 900.
 * Exit status 0 when it could run at all (failures are in the lines). */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const puppeteer = require('puppeteer-core');

const args = process.argv.slice(2);
function opt(name, dflt) {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
}
const page_file = path.resolve(args[0]);
const results = opt('--results') ? JSON.parse(fs.readFileSync(opt('--results'), 'utf8')) : null;
const widths = opt('--widths', '1280,800').split(',').map(Number);
const screens = opt('--screens');
const shotName = opt('--name', 'page');
const label = opt('--label', path.basename(path.dirname(page_file)));
const matchLimit = +opt('--match-limit', '1000000');  /* views of the viewer checked, spread evenly */
const chrome = process.env.CHROME || '/usr/bin/chromium';

function ok(name) { console.log('ok ' + label + ': ' + name); }
function notOk(name, why) { console.log('not ok ' + label + ': ' + name + (why ? ': ' + why : '')); }
function check(name, cond, why) { if (cond) ok(name); else notOk(name, why); }

/* In the page: SVG texts whose box leaves their SVG's box (0.5 px slack). */
function clippedTexts() {
  const out = [];
  document.querySelectorAll('svg text, svg circle.marker').forEach(function (t) {
    const svg = t.ownerSVGElement;
    if (!svg || (t.tagName === 'text' && !t.textContent)) return;
    const cs = getComputedStyle(t);
    if (cs.visibility === 'hidden' || cs.display === 'none') return;
    const a = t.getBoundingClientRect(), s = svg.getBoundingClientRect();
    if (a.width === 0 && a.height === 0) return;
    if (s.width === 0) return;  /* inside a closed section: not a view */
    if (a.left < s.left - 0.5 || a.right > s.right + 0.5 || a.top < s.top - 0.5 || a.bottom > s.bottom + 0.5)
      out.push((t.textContent || 'marker ' + t.getAttribute('cx')) + ' [' + Math.round(a.left - s.left) + ',' + Math.round(s.right - a.right) + ']');
  });
  return out;
}

async function main() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'tow-chrome-'));
  const browser = await puppeteer.launch({
    executablePath: chrome,
    headless: true,
    userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    for (const width of widths) {
      const page = await browser.newPage();
      const errors = [];
      page.on('pageerror', e => errors.push(String(e)));
      await page.setViewport({ width: width, height: width === 1024 ? 768 : 900 });
      await page.goto('file://' + page_file, { waitUntil: 'load' });
      await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
      check(width + ' px: the script runs without errors', errors.length === 0, errors.join('; '));

      /* The rule's own check: a text put outside an SVG on purpose is seen. */
      const seen = await page.evaluate(clip => {
        const svg = document.querySelector('svg');
        if (!svg) return true;
        const t = document.createElementNS('http://www.w3.org/2000/svg', 'text');
        t.setAttribute('x', -40); t.setAttribute('y', 12); t.textContent = 'sentinel';
        svg.appendChild(t);
        const found = eval('(' + clip + ')')().some(x => x.indexOf('sentinel') === 0);
        svg.removeChild(t);
        return found;
      }, clippedTexts.toString());
      check(width + ' px: the clipping check sees a text put outside its SVG', seen);

      /* The clipping rule over every view. */
      const bad = new Set();
      const addBad = list => list.forEach(x => bad.add(x));
      const matchCount = await page.evaluate(() => { const s = document.getElementById('match-select'); return s ? s.options.length : 0; });
      const picks = [];
      for (let j = 0; j < Math.min(matchCount, matchLimit); j++)
        picks.push(matchCount <= matchLimit ? j : Math.round(j * (matchCount - 1) / (matchLimit - 1)));
      for (const i of picks) {
        await page.evaluate(i => { const s = document.getElementById('match-select'); s.value = String(i); s.dispatchEvent(new Event('change')); }, i);
        addBad(await page.evaluate(clippedTexts));
      }
      const zooms = await page.evaluate(() => { const z = document.getElementById('zoom'); return z ? Array.from(z.options).map(o => o.value) : []; });
      for (const z of zooms) {
        await page.evaluate(z => { const s = document.getElementById('zoom'); s.value = z; s.dispatchEvent(new Event('change')); }, z);
        for (const frac of [0, 0.5, 1]) {
          await page.evaluate(f => { const t = document.getElementById('time'); t.value = String(Math.round(f * +t.max)); t.dispatchEvent(new Event('input')); }, frac);
          addBad(await page.evaluate(clippedTexts));
        }
      }
      /* Every entry report opened: at every width up to 40 entrants, at the
       * first width only above (a class of 128 draws 640 charts per width). */
      const openReports = width === widths[0] || await page.evaluate(() => document.querySelectorAll('details.entry').length <= 40);
      const entryCount = !openReports ? 0 : await page.evaluate(() => { document.querySelectorAll('details.entry').forEach(d => { d.open = true; }); return document.querySelectorAll('details.entry').length; });
      if (entryCount) {
        await new Promise(r => setTimeout(r, 50));
        await page.waitForFunction(n => document.querySelectorAll('details.entry .charts[data-drawn]').length >= n, { timeout: 60000 }, entryCount);
        addBad(await page.evaluate(clippedTexts));
      }
      const svgCount = await page.evaluate(() => document.querySelectorAll('svg').length);
      check(width + ' px: no SVG text leaves its SVG (' + picks.length + ' of ' + matchCount + ' matches, ' + zooms.length +
            ' zooms, ' + entryCount + ' entry reports, ' + svgCount + ' SVGs now)', bad.size === 0,
            Array.from(bad).slice(0, 8).join(' | '));

      const sw = await page.evaluate(() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]);
      check(width + ' px: no horizontal page scroll (scrollWidth ' + sw[0] + ', window ' + sw[1] + ')', sw[0] <= sw[1]);
      if (results && results.kind === 'tournament') await checkBracket(page, width, width === widths[0]);
      if (results && results.kind === 'league' && width === widths[0]) await checkLeague(page, width);
      if (screens) await shoot(page, width);
      await page.close();
    }
    if (args.indexOf('--present') >= 0 && results) await checkPresent(browser);
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

async function checkBracket(page, width, full) {
  await checkNamesAndSearch(page, width);
  if (!full) return;
  const dom = await page.evaluate(() => {
    const slots = Array.from(document.querySelectorAll('#bracket [data-entry][data-round]'))
      .map(e => [e.getAttribute('data-entry'), e.getAttribute('data-round'), e.getAttribute('title') || '', e.textContent]);
    const paths = document.querySelectorAll('#bracket svg.links path').length;
    const champ = document.getElementById('champion-box');
    const cr = champ ? champ.getBoundingClientRect() : null;
    const legend = document.getElementById('legend');
    return { slots: slots, paths: paths, champ: champ ? champ.textContent : '', champRight: cr ? cr.right + window.scrollX : 1e9,
             legend: legend ? legend.textContent : '' };
  });
  /* Rounds each entrant reached, from results.json. */
  const want = {};
  results.entrants.forEach(e => { want[e.id] = new Set(); });
  results.matches.forEach(m => { want[m.left].add(String(m.round)); want[m.right].add(String(m.round)); });
  results.byes.forEach(b => want[b.entry].add('1'));
  if (results.champion) want[results.champion].add('champion');
  const got = {};
  dom.slots.forEach(s => { const k = s[0] + '@' + s[1]; got[k] = (got[k] || 0) + 1; });
  const wrong = [];
  for (const id in want) {
    want[id].forEach(r => { if (got[id + '@' + r] !== 1) wrong.push(id + ' in round ' + r + ': ' + (got[id + '@' + r] || 0) + ' times'); });
  }
  for (const k in got) {
    const [id, r] = k.split('@');
    if (!want[id] || !want[id].has(r)) wrong.push(id + ' shown in round ' + r + ' it never reached');
  }
  check('every entrant once per round it reached (' + results.entrants.length + ' entrants, ' +
        dom.slots.length + ' places)', wrong.length === 0, wrong.slice(0, 5).join('; '));
  check('one connector per match and bye (' + dom.paths + ')',
        dom.paths === results.matches.length + results.byes.length,
        dom.paths + ' != ' + (results.matches.length + results.byes.length));
  check('the champion box names the champion', results.champion && dom.champ.indexOf(results.champion) >= 0, dom.champ);
  const untitled = dom.slots.filter(s => s[1] !== 'champion' && s[2].indexOf(s[0]) < 0);
  check('every name has its full text as a tooltip', untitled.length === 0, untitled.slice(0, 3).map(s => s[0]).join(', '));
  check('the legend explains x(1), seeding, the qualifying pull and the tie-break chain',
        /x\(1\) < 0/.test(dom.legend) && /qualifying pull/.test(dom.legend) && /x_integral/.test(dom.legend) &&
        /excitation_integral/.test(dom.legend) && /seed/.test(dom.legend), dom.legend.slice(0, 80));
  const seen = await page.evaluate(() => {
    document.getElementById('bz-final').click();
    const c = document.getElementById('champion-box').getBoundingClientRect();
    const w = document.getElementById('bracket-wrap').getBoundingClientRect();
    return c.left >= w.left - 1 && c.right <= w.right + 1 && c.top >= w.top - 1 && c.bottom <= w.bottom + 1 &&
           c.right <= window.innerWidth && c.width > 0;
  });
  check('the Final button brings the champion into view at ' + width + ' px', seen);
}

/* Names in the bracket and the search box, at one width. */
async function checkNamesAndSearch(page, width) {
  const names = await page.evaluate(() => {
    const ctx = document.createElement('canvas').getContext('2d');
    const cut = [], shown = {}, differ = [];
    let n = 0;
    document.querySelectorAll('#bracket .slot').forEach(s => {
      const nm = s.querySelector('.nm'), id = s.getAttribute('data-entry');
      n++;
      ctx.font = getComputedStyle(nm).font;
      if (nm.textContent !== id && ctx.measureText(id).width <= nm.clientWidth - 1) cut.push(id + ' as ' + nm.textContent);
      if (nm.textContent !== id && nm.textContent.indexOf('\u2026') < 0) cut.push(id + ' shown as ' + nm.textContent + ' without an ellipsis');
      if (shown[id] === undefined) shown[id] = nm.textContent;
      else if (shown[id] !== nm.textContent) differ.push(id + ': ' + shown[id] + ' / ' + nm.textContent);
    });
    return { n: n, cut: cut, differ: differ };
  });
  check(width + ' px: no name in the bracket is cut when its box could hold it (' + names.n + ' slots)',
        names.cut.length === 0, names.cut.slice(0, 4).join('; '));
  check(width + ' px: a name is cut the same way in every box, winner or loser', names.differ.length === 0, names.differ.slice(0, 4).join('; '));
  /* Rounds each entrant played in (a bye counts as round 1), from results.json. */
  const want = {};
  results.entrants.forEach(e => { want[e.id] = new Set(); });
  results.matches.forEach(m => { want[m.left].add(m.round); want[m.right].add(m.round); });
  results.byes.forEach(b => want[b.entry].add(1));
  const bad = await page.evaluate(want => {
    const out = [], find = document.getElementById('find-entrant'), wrap = document.getElementById('bracket-wrap');
    for (const id in want) {
      find.value = id;
      find.dispatchEvent(new Event('input'));
      const lit = Array.from(document.querySelectorAll('#bracket .slot.hl'));
      const ids = new Set(lit.map(n => n.getAttribute('data-entry')));
      const info = document.getElementById('path-info').textContent;
      if (lit.length !== want[id] || ids.size !== 1 || !ids.has(id)) out.push(id + ': ' + lit.length + ' boxes lit, ' + want[id] + ' wanted');
      else if (info.indexOf(id + ':') !== 0) out.push(id + ': the path line says ' + info.slice(0, 40));
      else {
        /* Its last box is in the wrap's view. */
        const last = lit.reduce((a, b) => (+b.getAttribute('data-round') >= +a.getAttribute('data-round') ? b : a));
        const r = last.getBoundingClientRect(), w = wrap.getBoundingClientRect();
        if (r.left < w.left - 1 || r.right > w.right + 1 || r.top < w.top - 1 || r.bottom > w.bottom + 1) out.push(id + ': its last box is not in view');
      }
    }
    find.value = ''; find.dispatchEvent(new Event('input'));
    return out;
  }, Object.fromEntries(Object.entries(want).map(([k, v]) => [k, v.size])));
  check(width + ' px: the find box finds every entrant (' + results.entrants.length + ') and lights every box it played in',
        bad.length === 0, bad.slice(0, 4).join('; '));
}

/* A league page: standings, heat map and entry reports in the order of
 * results.json's standings; head-to-head only where entries are level on
 * points; the colour scale printed, at the 95th percentile of |pull|
 * computed here from results.json's matrix; above 40 entries a canvas. */
async function checkLeague(page, width) {
  const st = results.standings, n = st.length;
  const dom = await page.evaluate(() => {
    const rows = Array.from(document.querySelectorAll('#standings tr[data-entry]')).map(r => [r.getAttribute('data-entry'), r.cells[6].textContent]);
    const heat = Array.from(document.querySelectorAll('#heatmap tr th.l')).map(t => t.textContent);
    const reports = Array.from(document.querySelectorAll('details.entry')).map(d => d.id.replace(/^entry-/, ''));
    const scale = document.getElementById('heat-scale');
    const cv = document.getElementById('heatmap-canvas');
    let hover = '';
    if (cv) {
      const b = cv.getBoundingClientRect();
      cv.dispatchEvent(new MouseEvent('mousemove', { clientX: b.right - 2, clientY: b.top + 36, bubbles: true }));
      hover = document.getElementById('heat-info').textContent;
    }
    return { rows: rows, heat: heat, reports: reports, scale: scale ? scale.textContent : '', canvas: !!cv, hover: hover,
             table: !!document.getElementById('heatmap') };
  });
  const order = st.map(s => s.id);
  check(width + ' px: league standings in rank order', dom.rows.map(r => r[0]).join() === order.join());
  const level = st.map(s => st.some(o => o !== s && o.points === s.points));
  const h2hBad = dom.rows.filter((r, i) => level[i] ? r[1] !== st[i].head_to_head.toFixed(1) : r[1] !== '-');
  check(width + ' px: head-to-head shown only for entries level on points (' + level.filter(Boolean).length + ' of ' + n + ')',
        h2hBad.length === 0, h2hBad.slice(0, 3).map(r => r.join(' ')).join('; '));
  check(width + ' px: entry reports in rank order', dom.reports.length === 0 || dom.reports.join() === order.join(), dom.reports.slice(0, 3).join());
  const ids = results.margin_matrix.ids, P = results.margin_matrix.pull, abs = [];
  for (let i = 0; i < ids.length; i++) for (let j = 0; j < ids.length; j++) if (i !== j && P[i][j] !== null) abs.push(Math.abs(P[i][j]));
  abs.sort((a, b) => a - b);
  const p95 = 1000 * abs[Math.floor(0.95 * (abs.length - 1))];
  const printed = /to \+?([0-9.]+) mm/.exec(dom.scale);
  check(width + ' px: the colour scale is printed, the 95th percentile of |pull| (' + p95.toFixed(3) + ' mm)',
        printed && Math.abs(+printed[1] - p95) <= 0.0005 + 1e-9, dom.scale.slice(0, 120));
  if (n > 40)
    check(width + ' px: above 40 entries the heat map is a canvas that names the pair on hover',
          dom.canvas && !dom.table && / against rank /.test(dom.hover), dom.hover);
  else
    check(width + ' px: the heat map rows in rank order', dom.heat.map(t => t.replace(/^\d+\. /, '')).join() === order.join(), dom.heat.slice(0, 3).join());
}

/* Class mode at 1024x768: every match in order, then the podium. */
async function checkPresent(browser) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', e => errors.push(String(e)));
  await page.setViewport({ width: 1024, height: 768 });
  await page.goto('file://' + page_file + '#present', { waitUntil: 'load' });
  await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
  const state = () => page.evaluate(() => {
    const p = document.getElementById('present');
    if (!p || p.style.display === 'none') return null;
    const fits = ['.pr-names', '.pr-result', '.pr-title'].every(sel => { const e = p.querySelector(sel); return e.scrollWidth <= e.clientWidth + 1; });
    const sizes = ['.pr-left', '.pr-right', '.pr-result', '.pr-title'].map(sel => parseFloat(getComputedStyle(p.querySelector(sel)).fontSize));
    /* The bracket filling in: the map's decided matches (the whole tree),
     * the zoom's slots (each fed by a match: its winner or a blank), the
     * current match framed, the smallest name size in the zoom. */
    const map = Array.from(p.querySelectorAll('.pr-map .pr-map-m.done')).map(e => +e.getAttribute('data-from'));
    const zoom = p.querySelector('.pr-bracket'), zb = zoom.getBoundingClientRect();
    const slots = Array.from(zoom.querySelectorAll('.pr-slot')).map(g => ({ from: g.hasAttribute('data-from') ? +g.getAttribute('data-from') : -1,
      entry: g.getAttribute('data-entry'), text: (g.querySelector('text') || { textContent: '' }).textContent,
      inside: (b => b.top >= zb.top - 1 && b.bottom <= zb.bottom + 1 && b.left >= zb.left - 1 && b.right <= zb.right + 1)(g.getBoundingClientRect()),
      size: g.querySelector('text') ? parseFloat(getComputedStyle(g.querySelector('text')).fontSize) : 1e9 }));
    const shown = !!p.querySelector('.pr-result.shown');
    return { map: map, slots: slots, shown: shown, mapShown: getComputedStyle(p.querySelector('.pr-map')).display !== 'none',
             now: !!zoom.querySelector('.pr-now'),
             kind: p.getAttribute('data-kind'), slide: p.getAttribute('data-slide'), match: p.getAttribute('data-match'),
             round: p.getAttribute('data-round'), champion: p.getAttribute('data-champion'), text: p.textContent,
             title: p.querySelector('.pr-title').textContent,
             fits: fits && p.scrollHeight <= p.clientHeight + 1, minSize: Math.min.apply(null, sizes) };
  });
  const seq = [], rounds = [], titles = [], problems = [], fills = [];
  let treeMin = 1e9, fillChecks = 0;
  /* After match k (k matches shown: those before this slide, and this
   * slide's own once its result shows) exactly k slots hold a winner: the
   * map marks those k, every slot of the zoom fed by one of them holds that
   * match's winner (results.json), every other fed slot is blank; on a
   * match slide the zoom frames the match and shows both its entrants. */
  function checkFill(s) {
    const before = s.kind === 'match' ? +s.match + (s.shown ? 1 : 0) : seq.length;
    const bad = [];
    const mapSet = new Set(s.map);
    if (s.map.length !== before || !results.matches.every((m, i) => (i < before) === mapSet.has(i)))
      bad.push('map marks ' + s.map.length + ' decided, want ' + before);
    let filled = 0;
    s.slots.forEach(x => {
      if (x.from < 0) return;
      if (x.from < before) {
        filled++;
        if (x.entry !== results.matches[x.from].winner || !x.text) bad.push('slot of match ' + x.from + ' shows ' + x.entry);
      } else if (x.entry !== null || x.text !== '') bad.push('slot of undecided match ' + x.from + ' shows ' + x.entry);
      if (!x.inside) bad.push('slot of match ' + x.from + ' outside the bracket box');
      treeMin = Math.min(treeMin, x.size);
    });
    if (!s.mapShown && filled !== before) bad.push('whole tree shown but ' + filled + ' slots filled, want ' + before);
    if (s.kind === 'match') {
      const m = results.matches[+s.match], names = new Set(s.slots.map(x => x.entry));
      if (!s.now || !names.has(m.left) || !names.has(m.right)) bad.push('match ' + s.match + ' not framed in the zoom');
    }
    fillChecks++;
    if (bad.length) fills.push('slide ' + s.slide + ': ' + bad.slice(0, 2).join(', '));
  }
  let s = await state(), steps = 0, minSize = 1e9;
  check('class mode opens at #present', s !== null);
  while (s && s.kind !== 'podium' && steps < 5000) {
    checkFill(s);
    if (s.kind === 'match') {
      seq.push(+s.match);
      if (!s.fits) problems.push('slide of match ' + s.match + ' overflows');
      minSize = Math.min(minSize, s.minSize);
      if (steps === 3) {   /* back and replay keep the order */
        await page.keyboard.press('b');
        const back = await state();
        await page.keyboard.press(' ');
        await page.keyboard.press('r');
        const again = await state();
        if (!back || back.slide === s.slide || !again || again.match !== s.match) problems.push('b then space then r did not return to match ' + s.match);
      }
    } else if (s.kind === 'round') { rounds.push(+s.round); titles.push(s.title); }
    if (screens && (steps === 0 || steps === 2)) {
      if (steps === 2) await new Promise(r => setTimeout(r, 4500));   /* the animation ends, the result shows */
      await page.screenshot({ path: path.join(screens, shotName + '-present-' + (steps === 0 ? 'round' : 'match') + '.png') });
    }
    /* The bracket after a match, deep in the field (128: round 1's 41st). */
    if (screens && steps === Math.min(41, Math.floor(results.matches.length / 2))) {
      await new Promise(r => setTimeout(r, 4500));
      await page.screenshot({ path: path.join(screens, shotName + '-present-bracket.png') });
    }
    /* Once per field, wait for the result: the slot this match fills holds
     * its winner on its own slide. */
    if (s.kind === 'match' && steps === 5) {
      await page.waitForSelector('#present .pr-result.shown', { timeout: 15000 });
      const done = await state();
      checkFill(done);
      if (!done.slots.some(x => x.from === +done.match && x.entry === results.matches[+done.match].winner) && done.match !== String(results.matches.length - 1))
        fills.push('match ' + done.match + ': its winner not in the next round\'s slot once shown');
    }
    await page.keyboard.press(' ');
    s = await state();
    steps++;
  }
  const want = results.matches.map((m, i) => i);
  const order = results.matches.every((m, i) => i === 0 || m.round >= results.matches[i - 1].round);
  check('class mode steps through every match in order (' + seq.length + ' of ' + want.length + ')',
        order && seq.length === want.length && seq.every((v, i) => v === want[i]), seq.slice(0, 10).join(','));
  const wantRounds = Array.from(new Set(results.matches.map(m => m.round)));
  check('class mode opens each round with its title (' + rounds.length + ' rounds)', rounds.join(',') === wantRounds.join(','), rounds.join(','));
  /* The names of the text and the page: the last three rounds by what is
   * left of the field, the others by number. */
  const R = Math.max.apply(null, wantRounds);
  const named = r => r === R ? 'Final' : r === R - 1 ? 'Semifinals' : r === R - 2 ? 'Quarterfinals' : 'Round ' + r;
  check('class mode names each round as the bracket does (' + titles.join(', ') + ')',
        titles.length === rounds.length && rounds.every((r, i) => titles[i] === named(r)), titles.join(','));
  check('class mode: back, replay and every slide fit 1024x768', problems.length === 0, problems.slice(0, 3).join('; '));
  check('class mode: names and results in large type (smallest ' + minSize + ' px)', minSize >= 32);
  check('class mode: the bracket fills in, after match k exactly k slots hold their winners (' + fillChecks + ' slides)',
        fills.length === 0 && fillChecks > seq.length, fills.slice(0, 3).join('; '));
  check('class mode: the bracket\'s names readable at 1024x768 (smallest ' + treeMin + ' px)', treeMin >= 18 && treeMin < 1e9);
  check('class mode ends on the podium naming the champion', s && s.kind === 'podium' && s.champion === results.champion &&
        s.text.indexOf(results.champion) >= 0, s ? s.kind + ' ' + s.champion : 'closed');
  if (screens) await page.screenshot({ path: path.join(screens, shotName + '-present-podium.png') });
  await page.keyboard.press('Escape');
  check('class mode: Esc leaves it, and the script ran without errors', (await state()) === null && errors.length === 0, errors.join('; '));
  await page.close();
}


async function shoot(page, width) {
  fs.mkdirSync(screens, { recursive: true });
  await page.evaluate(() => { document.querySelectorAll('details.entry').forEach((d, i) => { d.open = i === 0; }); window.scrollTo(0, 0); });
  await page.screenshot({ path: path.join(screens, shotName + '-' + width + '-top.png') });
  const rects = await page.evaluate(() => {
    function r(id) { const e = document.getElementById(id); if (!e) return null; const b = e.getBoundingClientRect(); return { x: b.left + scrollX, y: b.top + scrollY, w: b.width, h: b.height }; }
    return { champ: r('champion-box'), viewer: r('viewer'), entry: r('entry-reports') };
  });
  if (rects.champ) {
    await page.screenshot({ path: path.join(screens, shotName + '-' + width + '-final.png'),
                            clip: { x: 0, y: Math.max(0, rects.champ.y - 450), width: width, height: 900 } });
  }
  if (rects.viewer) {
    await page.screenshot({ path: path.join(screens, shotName + '-' + width + '-viewer.png'),
                            clip: { x: 0, y: rects.viewer.y, width: width, height: Math.min(1400, rects.viewer.h) } });
  }
  if (rects.entry) {
    await page.screenshot({ path: path.join(screens, shotName + '-' + width + '-entry.png'),
                            clip: { x: 0, y: rects.entry.y, width: width, height: Math.min(1600, rects.entry.h) } });
  }
}

main().catch(e => { console.log('not ok ' + label + ': the browser test ran: ' + (e && e.stack || e)); process.exit(1); });
