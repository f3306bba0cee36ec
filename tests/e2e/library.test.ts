/**
 * The npm package as a stranger uses it (issue 15): `scripts/buildLibrary.mjs` packs it, a scratch vite
 * project installs the tarball with three.js beside it, imports it with types checked by tsc, builds
 * for production and serves the build under a strict Content-Security-Policy
 * (`default-src 'self'; script-src 'self' 'wasm-unsafe-eval'`); Chromium draws the body with no
 * CSP violation and no request beyond the page's origin.
 */
import { execFileSync, spawn } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launchChromium } from '../support/appServer';
import { webgpuArgs } from '../support/chromium.mjs';

const root = process.cwd();
const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'";
const app = JSON.parse(readFileSync(join(root, 'package.json'), 'utf8'));
let scratch = '';
let preview: ReturnType<typeof spawn> | undefined;
let origin = '';

const freePort = () =>
  new Promise<number>((resolve) => {
    const s = createServer().listen(0, '127.0.0.1', () => {
      const address = s.address();
      s.close(() => resolve(typeof address === 'object' && address ? address.port : 0));
    });
  });

const files: Record<string, string> = {
  'index.html': `<!doctype html>
<html lang="en"><head><meta charset="UTF-8" /><title>scratch</title></head>
<body><atlas-body id="body" controls camera-orbit="20deg 80deg"></atlas-body>
<script type="module" src="./main.ts"></script></body></html>
`,
  // The package's files go where the host serves static files; the host says where.
  'main.ts': `import { type AtlasBodyElement, setAssetBase } from 'atlas-body';
setAssetBase(new URL('/atlas-body/', location.href));
const body = document.getElementById('body') as AtlasBodyElement;
body.addEventListener('load', () => {
  body.setParameters({ expression: [0.5] });
  document.title = \`loaded \${body.backend} \${body.getParameters().expression?.[0]}\`;
});
body.addEventListener('error', (e) => {
  document.title = \`error \${(e as unknown as CustomEvent<{ message: string }>).detail.message}\`;
});
`,
  'vite.config.js': `export default { preview: { headers: { 'Content-Security-Policy': ${JSON.stringify(CSP)} } } };
`,
  'tsconfig.json': JSON.stringify({
    compilerOptions: {
      target: 'ES2022',
      module: 'ESNext',
      moduleResolution: 'bundler',
      strict: true,
      noEmit: true,
      skipLibCheck: true,
      lib: ['ES2023', 'DOM'],
      types: [],
    },
    include: ['main.ts'],
  }),
};

beforeAll(async () => {
  execFileSync('node', ['scripts/buildLibrary.mjs'], { cwd: root, stdio: 'pipe' });
  scratch = mkdtempSync(join(tmpdir(), 'atlas-scratch-'));
  const tarball = join(root, 'dist-lib', `atlas-body-${app.version}.tgz`);
  const pkg = {
    name: 'scratch',
    private: true,
    type: 'module',
    dependencies: { 'atlas-body': `file:${tarball}`, three: app.dependencies.three },
    devDependencies: {
      vite: app.devDependencies.vite,
      typescript: app.devDependencies.typescript,
      '@types/three': app.devDependencies['@types/three'],
      '@webgpu/types': app.devDependencies['@webgpu/types'],
    },
  };
  writeFileSync(join(scratch, 'package.json'), JSON.stringify(pkg, null, 2));
  for (const [name, text] of Object.entries(files)) writeFileSync(join(scratch, name), text);
  execFileSync('npm', ['install', '--prefer-offline', '--no-audit', '--no-fund', '--ignore-scripts'], {
    cwd: scratch,
    stdio: 'pipe',
  });
  const installed = join(scratch, 'node_modules', 'atlas-body');
  for (const part of ['models', 'assets', 'clips', 'atlas_kinematics.wasm'])
    cpSync(join(installed, part), join(scratch, 'public', 'atlas-body', part), { recursive: true });
  try {
    execFileSync(join(scratch, 'node_modules', '.bin', 'tsc'), ['-p', '.'], { cwd: scratch, stdio: 'pipe' });
  } catch (error) {
    throw new Error(
      `the package's types do not check in the scratch project: ${String((error as { stdout?: Buffer }).stdout)}`,
    );
  }
  execFileSync(join(scratch, 'node_modules', '.bin', 'vite'), ['build', '--logLevel', 'warn'], {
    cwd: scratch,
    stdio: 'pipe',
  });
  const port = await freePort();
  origin = `http://127.0.0.1:${port}`;
  preview = spawn(
    join(scratch, 'node_modules', '.bin', 'vite'),
    ['preview', '--port', String(port), '--strictPort', '--host', '127.0.0.1'],
    {
      cwd: scratch,
      stdio: 'ignore',
    },
  );
  for (let t = 0; t < 100; t++) {
    if (
      await fetch(origin).then(
        (r) => r.ok,
        () => false,
      )
    )
      return;
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error('vite preview did not start');
}, 400_000);

afterAll(() => {
  preview?.kill();
  if (scratch) rmSync(scratch, { recursive: true, force: true });
});

describe('the npm package in a scratch project', () => {
  it('installs, type-checks, builds and draws the body under a strict CSP', async () => {
    const browser = await launchChromium(webgpuArgs);
    try {
      const page = await browser.context.newPage();
      const problems: string[] = [];
      const offOrigin: string[] = [];
      page.on('console', (m) => {
        if (/Content Security Policy|Refused to/.test(m.text())) problems.push(m.text());
      });
      page.on('pageerror', (e) => problems.push(e.message));
      page.on('request', (r) => {
        const url = new URL(r.url());
        if (url.protocol.startsWith('http') && url.origin !== origin) offOrigin.push(r.url());
      });
      const response = await page.goto(origin, { timeout: 60_000 });
      expect(response?.headers()['content-security-policy']).toBe(CSP);
      await page.waitForFunction(() => /^(loaded|error)/.test(document.title), null, { timeout: 180_000 });
      expect(await page.title()).toBe('loaded webgpu 0.5');
      // The body is drawn: skin-coloured pixels in the middle of the widget.
      const box = await page.locator('atlas-body').boundingBox();
      if (!box) throw new Error('no widget box');
      const png = await page.screenshot({
        clip: { x: box.x + box.width * 0.45, y: box.y + box.height * 0.4, width: 8, height: 8 },
      });
      expect(png.length).toBeGreaterThan(0);
      const rgb = await page.evaluate(async (bytes) => {
        const bitmap = await createImageBitmap(new Blob([new Uint8Array(bytes)], { type: 'image/png' }));
        const c = new OffscreenCanvas(bitmap.width, bitmap.height);
        const g = c.getContext('2d');
        g?.drawImage(bitmap, 0, 0);
        return Array.from(g?.getImageData(4, 4, 1, 1).data ?? []).slice(0, 3);
      }, Array.from(png));
      const [r, g, b] = rgb;
      expect(r > 90 && r > g && g > b, `torso pixel ${rgb}`).toBe(true);
      expect(problems).toEqual([]);
      expect(offOrigin).toEqual([]);
    } finally {
      await browser.close();
    }
  }, 300_000);
});
