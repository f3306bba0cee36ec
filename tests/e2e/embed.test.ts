/**
 * The iframe embed (`embed.html`) from a host page on another origin: the `ready`, `change`,
 * `parameters` and `exported` messages, the `set`, `get` and `export` commands, and the origin check — a
 * frame told to trust another origin answers nothing and posts nothing to this one.
 */
import type { ViteDevServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { launchChromium, startAppServer } from '../support/appServer';
import { webgpuArgs } from '../support/chromium.mjs';

let server: ViteDevServer | undefined;
let viewerOrigin = '';
let browser: Awaited<ReturnType<typeof launchChromium>> | undefined;

beforeAll(async () => {
  const started = await startAppServer();
  server = started.server;
  viewerOrigin = new URL(started.url).origin;
  browser = await launchChromium(webgpuArgs);
}, 120_000);

afterAll(async () => {
  await browser?.close();
  await server?.close();
});

describe('the iframe embed', () => {
  it('talks to its host only, by postMessage, on the origin it was given', async () => {
    if (!browser) throw new Error('no browser');
    // The same server under another host name is another origin.
    const hostOrigin = viewerOrigin.replace('127.0.0.1', 'localhost');
    const page = await browser.context.newPage();
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`${hostOrigin}/examples/host.html`, { timeout: 120_000 });
    const result = await page.evaluate(
      async ({ viewer, host }) => {
        const frame = (origin: string, params: string) => {
          const f = document.createElement('iframe');
          f.width = '320';
          f.height = '400';
          f.src = `${viewer}/embed.html?origin=${encodeURIComponent(origin)}&params=${encodeURIComponent(params)}`;
          document.body.append(f);
          return f;
        };
        const trusted = frame(host, JSON.stringify({ expression: [0.25] }));
        const other = frame('https://elsewhere.example', '{}');
        const fromOther: unknown[] = [];
        const inbox: { type: string; id?: number; [k: string]: unknown }[] = [];
        window.addEventListener('message', (e) => {
          if (e.source === other.contentWindow) fromOther.push(e.data);
          else if (e.source === trusted.contentWindow && e.origin === viewer) inbox.push(e.data);
        });
        const next = (match: (m: (typeof inbox)[number]) => boolean, ms = 200_000) =>
          new Promise<(typeof inbox)[number]>((resolve, reject) => {
            const t0 = performance.now();
            const look = () => {
              const m = inbox.find(match);
              if (m) resolve(m);
              else if (performance.now() - t0 > ms)
                reject(new Error(`no message after ${ms} ms: ${JSON.stringify(inbox)}`));
              else setTimeout(look, 50);
            };
            look();
          });
        const send = (message: unknown) => trusted.contentWindow?.postMessage(message, viewer);
        await next((m) => m.type === 'ready');
        send({ type: 'get', id: 1 });
        const got = (await next((m) => m.type === 'parameters' && m.id === 1)) as unknown as {
          parameters: { expression: number[] };
        };
        send({ type: 'set', parameters: { expression: [0.5] } });
        const changed = (await next((m) => m.type === 'change')) as unknown as { parameters: { expression: number[] } };
        send({ type: 'export', id: 2, format: 'png' });
        const png = (await next((m) => m.type === 'exported' && m.id === 2)) as unknown as { blob: Blob };
        send({ type: 'export', id: 3, format: 'glb' });
        const glb = (await next((m) => m.type === 'exported' && m.id === 3)) as unknown as { blob: Blob };
        send({ type: 'jump', id: 4 });
        const unknown = await next((m) => m.type === 'error' && m.id === 4);
        send({ type: 'set', id: 5, parameters: { surface: [1e30] } });
        const refused = await next((m) => m.type === 'error' && m.id === 5);
        // A third party (another origin, not the host) tells the frame to change: ignored.
        const attacker = document.createElement('iframe');
        attacker.src = `${viewer}/examples/host.html?attack`;
        document.body.append(attacker);
        await new Promise((r) => attacker.addEventListener('load', r, { once: true }));
        await new Promise((r) => setTimeout(r, 1500));
        send({ type: 'get', id: 6 });
        const afterAttack = (await next((m) => m.type === 'parameters' && m.id === 6)) as unknown as {
          parameters: { expression: number[] };
        };
        // The other frame trusts another origin: it takes nothing from this page and sends nothing here.
        other.contentWindow?.postMessage({ type: 'get', id: 9 }, viewer);
        await new Promise((r) => setTimeout(r, 3000));
        const head = async (b: Blob) => Array.from(new Uint8Array(await b.slice(0, 4).arrayBuffer()));
        return {
          loaded: got.parameters.expression[0],
          changed: changed.parameters.expression[0],
          png: await head(png.blob),
          glb: new TextDecoder().decode(new Uint8Array(await glb.blob.slice(0, 4).arrayBuffer())),
          glbBytes: glb.blob.size,
          unknown: unknown.message,
          refused: refused.message,
          fromOther,
          afterAttack: afterAttack.parameters.expression[0],
        };
      },
      { viewer: viewerOrigin, host: hostOrigin },
    );
    expect(result.loaded).toBe(0.25);
    expect(result.changed).toBe(0.5);
    expect(result.png).toEqual([0x89, 0x50, 0x4e, 0x47]);
    expect(result.glb).toBe('glTF');
    expect(result.glbBytes).toBeGreaterThan(1e6);
    expect(result.unknown).toBe('unknown command "jump" (set, get, export)');
    expect(result.refused).toMatch(/surface coefficients\[0\]: 1e\+30 is outside its hard limits/);
    expect(result.fromOther).toEqual([]);
    expect(result.afterAttack).toBe(0.5);
    expect(errors).toEqual([]);
    await page.close();
  }, 400_000);
});
