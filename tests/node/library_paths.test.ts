/**
 * The npm package's build and the app's build write to separate folders: `vite build` empties its
 * outDir (`dist/`) every time, so a package inside it (as `dist/lib/` was) is lost to the next
 * `npm run build`. Read from the configurations themselves, not restated.
 */
import { readFileSync } from 'node:fs';
import { join, relative, resolve } from 'node:path';
import { describe, expect, it } from 'vitest';
import appConfig from '../../vite.config';
import libConfig from '../../vite.lib.config';

const root = join(import.meta.dirname, '..', '..');
const inside = (dir: string, parent: string) => {
  const rel = relative(resolve(root, parent), resolve(root, dir));
  return rel === '' || (!rel.startsWith('..') && !rel.startsWith('/'));
};

describe('the package builds beside the app, not inside it', () => {
  const appOut = appConfig.build?.outDir ?? 'dist';
  const libOut = libConfig.build?.outDir;

  it("keeps the library's module and types out of the app's outDir", () => {
    expect(libOut).toBeDefined();
    expect(inside(String(libOut), appOut), `${libOut} inside ${appOut}`).toBe(false);
    const types = JSON.parse(readFileSync(join(root, 'tsconfig.lib.json'), 'utf8')).compilerOptions.outDir;
    expect(inside(types, String(libOut)), 'the .d.ts files go into the package').toBe(true);
    expect(inside(types, appOut)).toBe(false);
  });

  it('packs the tarball outside the app outDir too', () => {
    const script = readFileSync(join(root, 'scripts', 'buildLibrary.mjs'), 'utf8');
    const outRoot = /const outRoot = join\(root, '([^']+)'\)/.exec(script)?.[1];
    expect(outRoot, 'buildLibrary.mjs names its folder').toBeDefined();
    expect(inside(String(outRoot), appOut)).toBe(false);
    expect(script).toContain("'--pack-destination', outRoot");
  });
});
