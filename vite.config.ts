import react from '@vitejs/plugin-react';
import { defineConfig } from 'vite';
import { ortFiles } from './scripts/ortFiles.ts';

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
});
