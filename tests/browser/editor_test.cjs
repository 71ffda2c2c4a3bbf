#!/usr/bin/env node
/* editor_test.cjs - the live editor as a student uses it, in headless
 * Chromium (puppeteer-core drives Debian's chromium; nothing is downloaded).
 *
 *   node editor_test.cjs URL FILE.msl TOW SHOTS_DIR [TOKEN]
 *
 * URL is the editor (tow edit's "editor at", or tow serve's /edit), FILE
 * the file it edits (tow edit) and TOW the program (for tow check of the
 * saved file). With TOKEN the page is tow serve's: the token goes in the
 * URL's fragment, and "save" submits through the store.
 * Drags max_force past the volume limit and sees the rule turn red with its
 * message, drags it back and sees the margin against the house muscle
 * change, drags an excitation point and sees the integral the server
 * computes agree with the points, saves, and runs tow check on the saved
 * file: it must say what the page showed. Screenshots: start.png,
 * illegal.png, edited.png. Prints "ok NAME" / "not ok NAME" lines. */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { execFileSync } = require('child_process');
const puppeteer = require('puppeteer-core');

const [url, file, tow, shots, token] = process.argv.slice(2);
const label = token ? 'serve editor' : 'editor';
function ok(n) { console.log('ok ' + label + ': ' + n); }
function notOk(n, why) { console.log('not ok ' + label + ': ' + n + (why ? ' (' + why + ')' : '')); }
function check(n, cond, why) { if (cond) ok(n); else notOk(n, why); }

(async () => {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'tow-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium', headless: true, userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'],
  });
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    /* The browser's own favicon request is not the page's (tow serve has none). */
    page.on('console', (m) => { if (m.type() === 'error' && !/Failed to load resource/.test(m.text())) errors.push(m.text()); });
    page.on('response', (r) => { if (r.status() >= 400 && !/\/favicon\.ico$/.test(r.url())) errors.push(r.status() + ' ' + r.url()); });
    await page.setViewport({ width: 1280, height: 1500 });
    await page.goto(url + (token ? '#token=' + token : ''), { waitUntil: 'load' });
    /* One answer after the last change: nothing pending, nothing in flight. */
    let last = 0;
    async function settled() {
      await page.waitForFunction((n) => +(document.body.getAttribute('data-answered') || 0) > n &&
        !document.body.hasAttribute('data-busy'), { timeout: 30000 }, last);
      last = await page.evaluate(() => +document.body.getAttribute('data-answered'));
    }
    await settled();
    const text = (sel) => page.$eval(sel, (e) => e.textContent.trim()).catch(() => '');
    check('the page opens with its verdict', (await text('#verdict')) === 'legal', await text('#verdict'));
    const margin0 = await text('#margins .m[data-opponent="house"] .value');
    check('the margin against the house muscle is shown', /mm/.test(margin0), margin0);
    await page.screenshot({ path: path.join(shots, 'start.png'), fullPage: true });

    /* Drag the max_force slider to a value (a real mouse drag on its thumb). */
    async function dragSlider(key, value) {
      const r = await page.$(`.var[data-key="${key}"] input[type=range]`);
      const b = await r.boundingBox();
      const [min, max, cur] = await r.evaluate((e) => [+e.min, +e.max, +e.value]);
      const thumb = 10;   /* px, editor.css */
      const xOf = (v) => b.x + thumb / 2 + (b.width - thumb) * (v - min) / (max - min);
      await page.mouse.move(xOf(cur), b.y + b.height / 2);
      await page.mouse.down();
      for (let i = 1; i <= 8; i++) await page.mouse.move(xOf(cur + (value - cur) * i / 8), b.y + b.height / 2);
      await page.mouse.up();
      await settled();
      return page.evaluate((k) => TowEditor.state().cur[k], key);
    }
    const limit = await page.evaluate(() => TowEditor.answer().design.filter((d) => d.key === 'max_force')[0].legal_max);
    const over = await dragSlider('max_force', limit * 1.1);
    check('the slider went past the volume limit', over > limit, over + ' vs ' + limit);
    const row = await page.$eval('.var[data-key="max_force"]', (e) => ({ fail: e.classList.contains('fail'), msg: e.querySelector('.msg').textContent }));
    check('max_force turns red', row.fail);
    check('with the rule\'s message', /volume .* > 100 cm\^3/.test(row.msg), row.msg);
    const vol = await page.$eval('#derived .q[data-rule="volume"]', (e) => ({ fail: e.classList.contains('fail'), msg: e.querySelector('.msg').textContent }));
    check('the volume bar turns red with its message', vol.fail && /> 100 cm\^3/.test(vol.msg), vol.msg);
    check('the verdict says ILLEGAL', (await text('#verdict')) === 'ILLEGAL');
    await page.screenshot({ path: path.join(shots, 'illegal.png'), fullPage: true });

    const back = await dragSlider('max_force', limit * 0.9);
    check('dragged back under the limit', back < limit, back);
    const row2 = await page.$eval('.var[data-key="max_force"]', (e) => e.classList.contains('fail'));
    check('max_force is no longer red', !row2);
    check('the verdict is legal again', (await text('#verdict')) === 'legal');
    const margin1 = await text('#margins .m[data-opponent="house"] .value');
    check('the margin against the house muscle changed', margin1 && margin1 !== margin0, margin0 + ' -> ' + margin1);

    /* Drag the third excitation point 0.05 s earlier. */
    const before = await page.evaluate(() => TowEditor.state().exc.points.map((p) => p.slice()));
    const pi = Math.min(2, before.length - 1);
    const c = await page.$('#exc circle[data-index="' + pi + '"]');
    const cb = await c.boundingBox();
    const svgBox = await (await page.$('#exc')).boundingBox();
    const pxPerS = (svgBox.width * (560 - 52 - 12) / 560) / Math.max(1, before[before.length - 1][0]);
    await page.mouse.move(cb.x + cb.width / 2, cb.y + cb.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 5; i++) await page.mouse.move(cb.x + cb.width / 2 - pxPerS * 0.05 * i / 5, cb.y + cb.height / 2);
    await page.mouse.up();
    await settled();
    const after = await page.evaluate(() => TowEditor.state().exc);
    check('the excitation point moved', Math.abs(after.points[pi][0] - (before[pi][0] - 0.05)) < 0.01,
          JSON.stringify(before[pi]) + ' -> ' + JSON.stringify(after.points[pi]));
    /* The integral over 0..1 s of the points as the page holds them, held at
     * the ends (linear or step, as the format says): the server must agree. */
    function integral(ex) {
      const p = ex.points, clamp = (u) => Math.max(0, Math.min(1, u));
      let s = 0, t0 = 0, u0 = clamp(p[0][1]);
      for (let i = 0; i <= p.length; i++) {
        const t1 = i < p.length ? Math.min(1, p[i][0]) : 1, u1 = i < p.length ? clamp(p[i][1]) : u0;
        if (t1 > t0) s += ex.format === 'linear' ? (t1 - t0) * (u0 + u1) / 2 : (t1 - t0) * u0;
        t0 = Math.max(t0, t1); u0 = u1;
      }
      return s;
    }
    const served = await page.evaluate(() => TowEditor.answer().derived.excitation_integral_s);
    check('the integral the server shows is the points\' integral', Math.abs(served - integral(after)) < 1e-9,
          served + ' vs ' + integral(after));
    const barText = await text('#exc-bar .val');
    check('the integral bar shows it against the 0.5 s budget', /of 0\.5 s/.test(barText), barText);
    await page.screenshot({ path: path.join(shots, 'edited.png'), fullPage: true });

    /* undo takes the point back, redo brings the move again */
    await page.click('#undo');
    await settled();
    const undone = await page.evaluate((i) => TowEditor.state().exc.points[i], pi);
    check('undo takes the point back', undone[0] === before[pi][0] && undone[1] === before[pi][1], JSON.stringify(undone));
    await page.click('#redo');
    await settled();
    const redone = await page.evaluate((i) => TowEditor.state().exc.points[i], pi);
    check('redo moves it again', redone[0] === after.points[pi][0] && redone[1] === after.points[pi][1], JSON.stringify(redone));

    const shown = await page.evaluate(() => { const a = TowEditor.answer(); return { valid: a.valid, d: a.derived, sha: a.sha256 }; });
    await page.click('#save');
    await page.waitForFunction(() => document.body.hasAttribute('data-saved'), { timeout: 20000 });
    if (!token) {
      let out = '';
      try { out = execFileSync(tow, ['check', '--json', file], { encoding: 'utf8' }); } catch (e) { out = e.stdout; }
      let chk = JSON.parse(out);
      chk = Array.isArray(chk) ? chk[0] : chk;
      check('tow check of the saved file agrees with the page (verdict, volume, power, integral)',
            chk.valid === shown.valid && chk.derived.volume_cm3 === shown.d.volume_cm3 &&
            chk.derived.power_W === shown.d.power_W && chk.derived.excitation_integral_s === shown.d.excitation_integral_s,
            JSON.stringify(chk.derived) + ' vs ' + JSON.stringify(shown.d));
      check('the saved bytes are what the page judged', chk.sha256 === shown.sha, chk.sha256 + ' vs ' + shown.sha);
      check('the previous version is kept', fs.existsSync(file + '.~1~'));
    } else {
      const saved = await page.evaluate(() => document.body.getAttribute('data-saved'));
      check('submit stored the entry', saved === 'stored', saved);
      const stored = fs.readFileSync(file, 'utf8');
      let chk = JSON.parse(execFileSync(tow, ['check', '--json', file], { encoding: 'utf8' }));
      chk = Array.isArray(chk) ? chk[0] : chk;
      check('tow check of the stored file agrees with the page (verdict, volume, integral)',
            chk.valid === shown.valid && chk.derived.volume_cm3 === shown.d.volume_cm3 &&
            chk.derived.excitation_integral_s === shown.d.excitation_integral_s && stored.length > 0,
            JSON.stringify(chk.derived) + ' vs ' + JSON.stringify(shown.d));
    }
    check('no script error on the page', errors.length === 0, errors.join('; '));
  } catch (e) {
    notOk('the run finished', e.message);
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
})();
