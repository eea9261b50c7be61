// Drives headless Chromium over the DevTools protocol (no test framework, no browser download):
// opens URL, waits in real time until the page's title says its test is done, writes the page's
// test report (<pre id="isc-test-report">) and, if asked, a screenshot. Real time, because
// --virtual-time-budget does not wait for a page's fetches.
// The protocol goes over --remote-debugging-pipe: Chromium reads commands from its fd 3 and
// writes answers to its fd 4, each JSON message ended by a NUL byte. No WebSocket, no port, so
// any Node >= 18 does (Debian 12's nodejs 18 has no global WebSocket).
//   node cdp_page.mjs CHROMIUM URL REPORT.json [SCREENSHOT.png]
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [chromium, url, reportPath, screenshotPath] = process.argv.slice(2);
const profile = mkdtempSync(join(tmpdir(), 'isc-view-chromium-'));
const browser = spawn(chromium, ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', `--user-data-dir=${profile}`,
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1600,1000', '--hide-scrollbars',
  '--remote-debugging-pipe', 'about:blank'], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
const [toBrowser, fromBrowser] = [browser.stdio[3], browser.stdio[4]];
const deadline = setTimeout(() => finish(`timed out: the page at ${url} did not finish its test in 90 s`), 90_000);

let finishing = false;
async function finish(error) {
  if (finishing) return;
  finishing = true;
  clearTimeout(deadline);
  if (error) console.error(`cdp_page: ${error}`);
  // The profile goes once the browser is gone (it writes there until it exits).
  const gone = browser.exitCode !== null || browser.signalCode !== null
    ? Promise.resolve() : new Promise((r) => browser.once('exit', r));
  browser.kill('SIGKILL');
  await Promise.race([gone, new Promise((r) => setTimeout(r, 3000))]);
  try { rmSync(profile, { recursive: true, force: true }); } catch { /* best effort: a temporary folder */ }
  process.exit(error ? 1 : 0);
}

let stderrText = '';
browser.stderr.on('data', (chunk) => { stderrText = (stderrText + chunk).slice(-4000); });
browser.once('exit', (code, signal) => {
  if (!finishing) finish(`chromium exited (${code ?? signal}) before the test was done; its last words:\n${stderrText}`);
});
toBrowser.on('error', (e) => finish(`writing to chromium's pipe: ${e.message}`));
fromBrowser.on('error', (e) => finish(`reading chromium's pipe: ${e.message}`));

let nextId = 0;
const waiting = new Map();
function onMessage(text) {
  const msg = JSON.parse(text);
  if (msg.id !== undefined && waiting.has(msg.id)) {
    const { resolve, reject } = waiting.get(msg.id);
    waiting.delete(msg.id);
    if (msg.error) reject(new Error(JSON.stringify(msg.error))); else resolve(msg.result);
  }
}
// Messages are NUL-terminated; a chunk may hold several, or part of one (a screenshot is MBs).
let pending = [];
fromBrowser.on('data', (chunk) => {
  let start = 0;
  for (let nul = chunk.indexOf(0); nul !== -1; nul = chunk.indexOf(0, start)) {
    pending.push(chunk.subarray(start, nul));
    onMessage(Buffer.concat(pending).toString('utf8'));
    pending = [];
    start = nul + 1;
  }
  if (start < chunk.length) pending.push(chunk.subarray(start));
});
const send = (method, params = {}, sessionId = undefined) => new Promise((resolve, reject) => {
  const id = ++nextId;
  waiting.set(id, { resolve, reject });
  toBrowser.write(JSON.stringify({ id, method, params, sessionId }) + '\0');
});

try {
  const { targetId } = await send('Target.createTarget', { url });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const evaluate = async (expression) => (await send('Runtime.evaluate', { expression, returnByValue: true }, sessionId)).result.value;
  while ((await evaluate('document.title')) !== 'isc-view: test done') await new Promise((r) => setTimeout(r, 200));
  writeFileSync(reportPath, await evaluate("document.getElementById('isc-test-report').textContent"));
  if (screenshotPath) {
    await new Promise((r) => setTimeout(r, 300));  // one more frame after the last update
    const { data } = await send('Page.captureScreenshot', { format: 'png' }, sessionId);
    writeFileSync(screenshotPath, Buffer.from(data, 'base64'));
  }
  finish();
} catch (e) {
  finish(e.message);
}
