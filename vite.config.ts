import react from '@vitejs/plugin-react';
import { defineConfig } from 'vite';
import { ortFallbackUrls, ortFiles } from './scripts/ortFiles.ts';

export default defineConfig({
  plugins: [react(), ortFiles()],
  server: {
    // Opening a browser is what `npm start` promises; a headless machine just prints the URL.
    open: !process.env.CI,
    port: 5173,
  },
  // Pre-bundle up front: a dependency discovered mid-test makes vite reload the browser-test page.
  optimizeDeps: {
    include: [
      'three/webgpu',
      'three/tsl',
      'three/addons/controls/OrbitControls.js',
      'react',
      'react-dom/client',
      'react/jsx-dev-runtime',
      // Imported on demand by loadOrt, after the first frame.
      'onnxruntime-web/wasm',
      'onnxruntime-web',
    ],
  },
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 2048,
  },
  // The perception Worker (src/fit/perception/perception.worker.ts) loads onnxruntime-web as the page
  // does: as ES modules (its builds stay separate chunks), with the same fallback rewrite, or its
  // bundle would carry a second copy of both wasm binaries (44 MB) into assets/.
  worker: {
    format: 'es',
    plugins: () => [ortFallbackUrls()],
  },
});
