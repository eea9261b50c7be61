// Drives headless Chromium over the DevTools protocol with Node's own WebSocket (no test
// framework, no browser download): opens URL, waits in real time until the page's title says
// its test is done, writes the page's test report (<pre id="isc-test-report">) and, if asked,
// a screenshot. Real time, because --virtual-time-budget does not wait for a page's fetches.
//   node --experimental-websocket cdp_page.mjs CHROMIUM URL REPORT.json [SCREENSHOT.png]
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [chromium, url, reportPath, screenshotPath] = process.argv.slice(2);
const profile = mkdtempSync(join(tmpdir(), 'isc-view-chromium-'));
const browser = spawn(chromium, ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', `--user-data-dir=${profile}`,
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1600,1000', '--hide-scrollbars',
  '--remote-debugging-port=0', 'about:blank'], { stdio: ['ignore', 'ignore', 'pipe'] });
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

const endpoint = await new Promise((resolve) => {
  let text = '';
  browser.stderr.on('data', (chunk) => {
    text += chunk;
    const m = text.match(/DevTools listening on (ws:\/\/\S+)/);
    if (m) resolve(m[1]);
  });
  browser.once('exit', (code) => { if (!finishing) finish(`chromium exited (${code}) before it listened`); });
});

const ws = new WebSocket(endpoint);
await new Promise((resolve, reject) => { ws.onopen = resolve; ws.onerror = reject; });
let nextId = 0;
const waiting = new Map();
ws.onmessage = (m) => {
  const msg = JSON.parse(m.data);
  if (msg.id !== undefined && waiting.has(msg.id)) {
    const { resolve, reject } = waiting.get(msg.id);
    waiting.delete(msg.id);
    if (msg.error) reject(new Error(JSON.stringify(msg.error))); else resolve(msg.result);
  }
};
const send = (method, params = {}, sessionId = undefined) => new Promise((resolve, reject) => {
  const id = ++nextId;
  waiting.set(id, { resolve, reject });
  ws.send(JSON.stringify({ id, method, params, sessionId }));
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
