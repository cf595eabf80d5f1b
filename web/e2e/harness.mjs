// Shared by the end-to-end test and the benchmark: start a real planet-server on a free port,
// launch Debian's headless Chromium (WebGL through SwiftShader) with playwright-core, and wait
// for the viewer's statistics (window.__planetViewer).
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import { chromium } from 'playwright-core';

export const WEB_DIR = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const REPO_DIR = resolve(WEB_DIR, '..');

export const CHROMIUM_ARGS = [
  '--no-sandbox', '--enable-unsafe-swiftshader', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
  '--use-angle=swiftshader', '--ignore-gpu-blocklist',
];

// Starts `server` (planet-server) on a free port; resolves to { url, port, process, log, stop }.
export function startServer(server, { webRoot = join(WEB_DIR, 'dist'), extraArgs = [], timeoutMs = 60000 } = {}) {
  if (!existsSync(server)) throw new Error(`planet-server not found at ${server}`);
  if (!existsSync(join(webRoot, 'index.html'))) throw new Error(`no viewer build in ${webRoot} (run npm run build in web/)`);
  const child = spawn(server, ['--port', '0', '--address', '127.0.0.1', '--web-root', webRoot, ...extraArgs], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  const log = [];
  return new Promise((resolvePromise, reject) => {
    const timer = setTimeout(() => reject(new Error(`planet-server did not report its port in ${timeoutMs} ms:\n${log.join('')}`)), timeoutMs);
    const onData = (chunk) => {
      const text = chunk.toString();
      if (log.length < 2000) log.push(text);
      const match = /\(port (\d+)\)/.exec(log.join(''));
      if (match) {
        clearTimeout(timer);
        const port = Number(match[1]);
        resolvePromise({
          port, url: `http://127.0.0.1:${port}/`, process: child, log,
          stop: () => new Promise((done) => {
            if (child.exitCode !== null) return done();
            child.once('exit', () => done());
            child.kill('SIGTERM');
          }),
        });
      }
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', onData);
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`planet-server exited with ${code}:\n${log.join('')}`));
    });
  });
}

export function launchBrowser() {
  const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';
  if (!existsSync(executablePath)) throw new Error(`Chromium not found at ${executablePath} (apt-get install chromium)`);
  return chromium.launch({ executablePath, headless: true, args: CHROMIUM_ARGS, timeout: 120000 });
}

// Opens a page and collects console errors and page errors into `errors`.
export async function openPage(browser, { width = 640, height = 480 } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(`console: ${message.text()}`);
  });
  page.on('pageerror', (error) => errors.push(`page: ${error.stack ?? error.message}`));
  return { context, page, errors };
}

export const stats = (page) => page.evaluate(() => window.__planetViewer?.stats ?? null);

// Waits until predicate(stats) holds; throws with the last statistics after timeoutMs.
export async function waitForStats(page, predicate, { timeoutMs = 180000, what = 'the viewer' } = {}) {
  const start = Date.now();
  let last = null;
  while (Date.now() - start < timeoutMs) {
    last = await stats(page);
    if (last && predicate(last)) return last;
    await page.waitForTimeout(200);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}; last stats: ${JSON.stringify(last)}`);
}
