import react from '@vitejs/plugin-react';
import { defineConfig } from 'vite';

export default defineConfig({
  plugins: [react()],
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
    ],
  },
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 2048,
  },
});
