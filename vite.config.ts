// Vite serves and builds the static page; the engine runs in a module Web Worker (worker/).
import { defineConfig, type Plugin } from 'vite';

/**
 * The built page's Content-Security-Policy: index.html's, without the dev server's socket (`ws://127.0.0.1:*` in
 * connect-src, which only `npm start`'s hot reload needs). A build whose policy still names a ws: source fails.
 */
export function builtPageCsp(html: string): string {
  const out = html.replace(/(connect-src 'self') ws:\/\/127\.0\.0\.1:\*/, '$1');
  if (/Content-Security-Policy[^>]*ws:/.test(out)) throw new Error('the built page\'s CSP still allows a ws: source');
  return out;
}

const builtCsp: Plugin = { name: 'built-page-csp', apply: 'build', transformIndexHtml: builtPageCsp };

export default defineConfig({
  base: './',
  worker: { format: 'es' },
  build: { target: 'es2022', outDir: 'dist' },
  server: { host: '127.0.0.1', port: 5173 },
  plugins: [builtCsp],
});
