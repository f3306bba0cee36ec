/** The Chromium binary: $CHROME_PATH, else /usr/bin/chromium. */
export const chromePath: string;
/** One line telling how to get Chromium. */
export const chromeMissingHint: string;
/** Whether the binary exists. */
export function hasChromium(): boolean;
/** Flags every run needs. */
export const baseArgs: string[];
/** Flags that turn WebGPU on, on SwiftShader where there is no GPU. */
export const webgpuArgs: string[];
/** The Vulkan setup without WebGPU. */
export const noWebgpuArgs: string[];
/** Environment for Dawn for Node to find SwiftShader. */
export const dawnEnv: Record<string, string>;
