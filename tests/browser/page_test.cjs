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
 *     x(1), seeding and the tie-break chain, the champion box is within
 *     1280 px.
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
  document.querySelectorAll('svg text').forEach(function (t) {
    const svg = t.ownerSVGElement;
    if (!svg || !t.textContent) return;
    const cs = getComputedStyle(t);
    if (cs.visibility === 'hidden' || cs.display === 'none') return;
    const a = t.getBoundingClientRect(), s = svg.getBoundingClientRect();
    if (a.width === 0 && a.height === 0) return;
    if (s.width === 0) return;  /* inside a closed section: not a view */
    if (a.left < s.left - 0.5 || a.right > s.right + 0.5 || a.top < s.top - 0.5 || a.bottom > s.bottom + 0.5)
      out.push(t.textContent + ' [' + Math.round(a.left - s.left) + ',' + Math.round(s.right - a.right) + ']');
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
      await page.setViewport({ width: width, height: 900 });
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
      const entryCount = await page.evaluate(() => { document.querySelectorAll('details.entry').forEach(d => { d.open = true; }); return document.querySelectorAll('details.entry').length; });
      if (entryCount) {
        await new Promise(r => setTimeout(r, 50));
        await page.waitForFunction(n => document.querySelectorAll('details.entry .charts[data-drawn]').length >= n, { timeout: 60000 }, entryCount);
        addBad(await page.evaluate(clippedTexts));
      }
      const svgCount = await page.evaluate(() => document.querySelectorAll('svg').length);
      check(width + ' px: no SVG text leaves its SVG (' + picks.length + ' of ' + matchCount + ' matches, ' + zooms.length +
            ' zooms, ' + entryCount + ' entry reports, ' + svgCount + ' SVGs now)', bad.size === 0,
            Array.from(bad).slice(0, 8).join(' | '));

      if (results && results.kind === 'tournament' && width === widths[0]) await checkBracket(page, width);
      if (screens) await shoot(page, width);
      await page.close();
    }
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

async function checkBracket(page, width) {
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
  check('the final and the champion fit ' + width + ' px', dom.champRight <= width, 'champion box ends at ' + Math.round(dom.champRight) + ' px');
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
