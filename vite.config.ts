import react from '@vitejs/plugin-react';
import { defineConfig } from 'vite';

export default defineConfig({
  plugins: [react()],
  server: {
    // Opening a browser is what `npm start` promises; a headless machine just prints the URL.
    open: !process.env.CI,
    port: 5173,
  },
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 2048,
  },
});
