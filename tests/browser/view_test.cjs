#!/usr/bin/env node
/* view_test.cjs - `tow view`'s page as a person uses it, in headless
 * Chromium (puppeteer-core drives the Debian chromium; nothing is
 * downloaded).
 *
 *   node view_test.cjs PAGE.html --expect I:X_MM:ABSENT_SIDE:FILL1:FILL2 [--expect ...]
 *
 * For each --expect (I: the file's index in the page; X_MM: the .mot's last
 * x in mm, read from the file by the caller; ABSENT_SIDE: left, right or
 * none; FILL1, FILL2: the colours the muscles must have at the last
 * sample, e.g. rgb(255,0,0) for activation 1, or empty): choose that file, check the block's position label at the last
 * sample is X_MM (to the label's 0.001 mm), that an absent side's muscle is
 * not drawn, and that play advances the time. Prints "ok NAME" or "not ok
 * NAME: why", one per check. Exit status 0 when it could run at all. */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const puppeteer = require('puppeteer-core');

const args = process.argv.slice(2);
const page_file = path.resolve(args[0]);
const expects = [];
for (let i = 1; i < args.length; i++)
  if (args[i] === '--expect') {
    const [idx, xmm, absent, fill1, fill2] = args[++i].split(':');
    expects.push({ idx: +idx, xmm: +xmm, absent: absent || 'none', fill: [fill1 || '', fill2 || ''] });
  }
const chrome = process.env.CHROME || '/usr/bin/chromium';
function ok(name) { console.log('ok view: ' + name); }
function notOk(name, why) { console.log('not ok view: ' + name + (why ? ': ' + why : '')); }
function check(name, cond, why) { if (cond) ok(name); else notOk(name, why); }

/* The animation's label: "t = 0.123 s   x = -1.234 mm   a = ..." (in the page). */
function labelText() {
  const t = Array.from(document.querySelectorAll('#anim text')).find(n => /^t = /.test(n.textContent));
  return t ? t.textContent : '';
}
function parseLabel(text) {
  const t = /t = (-?[0-9.]+) s/.exec(text), x = /x = ([-+]?[0-9.]+) mm/.exec(text);
  return { t: t ? +t[1] : NaN, x: x ? +x[1] : NaN };
}

async function main() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'tow-chrome-'));
  const browser = await puppeteer.launch({
    executablePath: chrome, headless: true, userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', e => errors.push(String(e)));
    await page.setViewport({ width: 1280, height: 900 });
    await page.goto('file://' + page_file, { waitUntil: 'load' });
    await page.waitForSelector('body[data-ready="1"]', { timeout: 30000 });
    check('the page loads and its script runs without errors', errors.length === 0, errors.join('; '));
    const count = await page.$$eval('#match-select option', o => o.length);
    check('one entry in the menu per file (' + count + ')', count === expects.length, count + ' options');
    check('a speed control (gear)', await page.$('#gear') !== null);
    for (const e of expects) {
      const name = 'file ' + e.idx;
      await page.evaluate(i => { const s = document.getElementById('match-select'); s.value = i; s.dispatchEvent(new Event('change')); }, e.idx);
      /* Play at real time and see the time advance. */
      await page.evaluate(() => { const g = document.getElementById('gear'); g.value = '1'; g.dispatchEvent(new Event('change')); });
      const before = parseLabel(await page.evaluate(labelText));
      /* The charts' time cursor where the animation starts (t = 0). */
      const cursorX = await page.$$eval('#charts svg line[stroke="#0a0"]', ls => ls.map(l => +l.getAttribute('x1')));
      await page.click('#play');
      await page.waitForFunction(t0 => {
        const t = Array.from(document.querySelectorAll('#anim text')).find(n => /^t = /.test(n.textContent));
        const m = t && /t = (-?[0-9.]+) s/.exec(t.textContent);
        return m && +m[1] > t0;
      }, { timeout: 60000 }, before.t).then(() => ok(name + ': play advances the time'),
                                            () => notOk(name + ': play advances the time', 'stuck at t = ' + before.t));
      await page.evaluate(() => { const b = document.getElementById('play'); if (b.textContent === 'pause') b.click(); });
      /* The last sample: the block where the file ends. */
      await page.evaluate(() => { const s = document.getElementById('time'); s.value = s.max; s.dispatchEvent(new Event('input')); });
      const end = parseLabel(await page.evaluate(labelText));
      check(name + ': the block ends at the file\'s last x (' + e.xmm.toFixed(3) + ' mm)',
            Math.abs(end.x - e.xmm) <= 0.0015, 'label says ' + end.x + ' mm');
      const cursorEnd = await page.$$eval('#charts svg line[stroke="#0a0"]', ls => ls.map(l => +l.getAttribute('x1')));
      check(name + ': a time cursor on every chart, moved with the animation (' + cursorEnd.length + ')',
            cursorEnd.length === 5 && cursorEnd.every((v, i) => v > cursorX[i]), JSON.stringify([cursorX, cursorEnd]));
      /* The whole track, so both muscles are in the window. */
      await page.evaluate(() => { const z = document.getElementById('zoom'); z.value = 'track'; z.dispatchEvent(new Event('change')); });
      const widths = await page.$$eval('#anim rect', rs => rs.map(r => ({ w: +r.getAttribute('width'), fill: r.getAttribute('fill') })));
      /* rects: supports (2), muscle 1, muscle 2, block */
      const m1 = widths[2], m2 = widths[3];
      if (e.absent === 'left')
        check(name + ': no left muscle drawn, the right one is', m1.w === 0 && m2.w > 0, JSON.stringify(widths));
      else
        check(name + ': both muscles drawn', m1.w > 0 && m2.w > 0, JSON.stringify(widths));
      check(name + ': muscles coloured by activation at the end (' + e.fill.join(' ') + ')',
            [m1, m2].every((m, i) => !e.fill[i] || m.fill === e.fill[i]), m1.fill + ' ' + m2.fill);
    }
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}
main().catch(e => { console.log('not ok view: the browser test ran: ' + e); });
