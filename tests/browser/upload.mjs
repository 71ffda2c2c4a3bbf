// upload.mjs - a student's upload in a real browser: Debian's Chromium,
// headless, driven by puppeteer-core, with JavaScript switched off (the
// pages must work without it). Prints "ok NAME" / "not ok NAME" lines for
// tests/run-all; tests/cli/test_serve_browser.sh starts the server.
//
// usage: node upload.mjs URL TOKEN LEGAL.msl ILLEGAL.msl SHOTS_DIR
import puppeteer from 'puppeteer-core';
import { createHash } from 'node:crypto';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [url, token, legalFile, illegalFile, shots] = process.argv.slice(2);
let failed = 0;
const ok = (name) => console.log(`ok ${name}`);
const notOk = (name, why) => { failed++; console.log(`not ok ${name}${why ? ` (${why})` : ''}`); };
const eq = (name, got, want) => (got === want ? ok(name) : notOk(name, `got '${got}', wanted '${want}'`));
const sha256 = (file) => createHash('sha256').update(readFileSync(file)).digest('hex');

// A fresh profile each run; the flags this machine's headless Chromium needs.
const profile = mkdtempSync(join(tmpdir(), 'tow-chromium-'));
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  userDataDir: profile,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--disable-dev-shm-usage'],
});

// Fill the upload form on / and send it, as a student does.
async function upload(page, file) {
  await page.goto(`${url}/`, { waitUntil: 'load' });
  await page.type('form[action="/submit"] input[name="token"]', token);
  const input = await page.$('form[action="/submit"] input[type="file"]');
  await input.uploadFile(file);
  await Promise.all([page.waitForNavigation({ waitUntil: 'load' }),
                     page.click('form[action="/submit"] button[type="submit"]')]);
}
const text = (page, sel) => page.$eval(sel, (e) => e.textContent.trim());

try {
  const page = await browser.newPage();
  await page.setJavaScriptEnabled(false);
  await page.setViewport({ width: 1100, height: 900 });

  const home = await page.goto(`${url}/`, { waitUntil: 'load' });
  eq('browser: the form page opens', home.status(), 200);
  eq('browser: its title', await page.title(), 'Submit your muscle - virtual muscle tug of war');
  await page.screenshot({ path: join(shots, 'home.png'), fullPage: true });

  await upload(page, legalFile);
  eq('browser: a legal entry is shown legal', await text(page, '#verdict'), 'legal');
  eq('browser: with the SHA-256 of the file sent', await text(page, '#sha256'), sha256(legalFile));
  const stored = await text(page, '#stored');
  if (/^Stored as your current entry/.test(stored)) ok('browser: and says it was stored');
  else notOk('browser: and says it was stored', stored);
  const versions = await page.$$eval('#versions tbody tr', (rows) => rows.map((r) => r.textContent));
  if (versions.length >= 1 && versions[0].includes(sha256(legalFile)) && versions[0].includes('current'))
    ok('browser: the version list starts with it, current');
  else notOk('browser: the version list starts with it, current', JSON.stringify(versions));
  await page.screenshot({ path: join(shots, 'legal.png'), fullPage: true });

  await upload(page, illegalFile);
  eq('browser: an illegal entry is shown ILLEGAL', await text(page, '#verdict'), 'ILLEGAL');
  const problems = await page.$$eval('#problems li', (li) => li.map((x) => x.textContent));
  if (problems.some((p) => p.startsWith('volume line 12: volume 102.9 cm^3 > 100 cm^3')))
    ok('browser: with the broken rule, its line and why');
  else notOk('browser: with the broken rule, its line and why', JSON.stringify(problems));
  if (/^Not stored/.test(await text(page, '#stored'))) ok('browser: and says nothing was stored');
  else notOk('browser: and says nothing was stored', await text(page, '#stored'));
  await page.screenshot({ path: join(shots, 'illegal.png'), fullPage: true });

  // The "my versions" form on / (a POST with the token, no JavaScript).
  await page.goto(`${url}/`, { waitUntil: 'load' });
  await page.type('form[action="/me"] input[name="token"]', token);
  await Promise.all([page.waitForNavigation({ waitUntil: 'load' }),
                     page.click('form[action="/me"] button[type="submit"]')]);
  const mine = await page.$$eval('#versions tbody tr', (rows) => rows.map((r) => r.textContent));
  eq('browser: my page lists the one stored version', mine.length, 1);
  const html = await page.content();
  if (html.includes(token)) notOk('browser: the token is nowhere in the page');
  else ok('browser: the token is nowhere in the page');
  await page.screenshot({ path: join(shots, 'mine.png'), fullPage: true });
} catch (e) {
  notOk('browser: the test ran to its end', e.message);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
