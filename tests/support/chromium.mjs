// How ATLAS Web starts Chromium for tests and benchmarks: which binary, and the flags that give
// WebGPU on SwiftShader where the machine has no GPU. Shared by vitest, the e2e tests and bench/.
import { existsSync } from 'node:fs';

/** The Chromium binary: $CHROME_PATH, else Debian's /usr/bin/chromium. */
export const chromePath = process.env.CHROME_PATH || '/usr/bin/chromium';

/** One line telling how to get Chromium, printed where it is missing. */
export const chromeMissingHint =
  `Chromium not found at ${chromePath}: install it (Debian/Ubuntu: sudo apt-get install -y chromium) ` +
  'or set CHROME_PATH to a Chromium or Chrome binary.';

/** Whether the binary exists. */
export function hasChromium() {
  return existsSync(chromePath);
}

/** Flags every run needs: headless on a closed network, no first-run work, no sandbox as root. */
export const baseArgs = [
  '--no-sandbox',
  '--disable-gpu-sandbox',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

/** Flags that turn WebGPU on (compute and canvas), on SwiftShader's Vulkan where there is no GPU. */
export const webgpuArgs = [
  '--enable-unsafe-webgpu',
  '--enable-features=Vulkan',
  '--use-vulkan=swiftshader',
  '--use-angle=swiftshader',
];

/** The same Vulkan setup, but without WebGPU: for tests of the page's message where WebGPU is absent. */
export const noWebgpuArgs = webgpuArgs.filter((a) => a !== '--enable-unsafe-webgpu');

/** Where Dawn for Node (`webgpu` package) finds SwiftShader's Vulkan driver shipped with Chromium. */
export const dawnEnv = {
  VK_ICD_FILENAMES: '/usr/lib/chromium/vk_swiftshader_icd.json',
  LD_LIBRARY_PATH: '/usr/lib/chromium',
};
