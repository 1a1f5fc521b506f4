// Vite serves and builds the static page; the engine runs in a module Web Worker (worker/).
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  worker: { format: 'es' },
  build: { target: 'es2022', outDir: 'dist' },
  server: { host: '127.0.0.1', port: 5173 },
});
