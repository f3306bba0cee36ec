import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { type BrowserContext, chromium } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';
import { baseArgs, chromePath } from './chromium.mjs';

/** The app's vite dev server on a free port, as `npm start` runs it (without opening a browser or watching files). */
export async function startAppServer(): Promise<{ server: ViteDevServer; url: string }> {
  const server = await createServer({
    configFile: join(process.cwd(), 'vite.config.ts'),
    // No file watching: an edit elsewhere in the tree must not hot-reload a page mid-test (a reload
    // remounts the app and hides what the test is watching for).
    server: { port: 0, open: false, host: '127.0.0.1', watch: null, hmr: false },
    logLevel: 'error',
  });
  await server.listen();
  const url = server.resolvedUrls?.local[0];
  if (!url) throw new Error('vite did not report a URL');
  return { server, url };
}

/** A fresh headless Chromium profile with `extraArgs`; close it with `close()`. */
export async function launchChromium(
  extraArgs: string[],
): Promise<{ context: BrowserContext; close(): Promise<void> }> {
  const profile = mkdtempSync(join(tmpdir(), 'atlas-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromePath,
    headless: true,
    args: [...baseArgs, ...extraArgs],
    viewport: { width: 800, height: 600 },
  });
  return {
    context,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
