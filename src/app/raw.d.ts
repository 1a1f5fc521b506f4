/// <reference types="vite/client" />
/// <reference types="vite-plugin-pwa/client" />
// Vite's import forms the page uses (`?raw`, `?worker&inline`, import.meta.glob, import.meta.env) and
// vite-plugin-pwa's registration module (src/app/platform.ts).

/** Vite's `?raw` imports: a file's text, bundled (docs/teachers.md for the teacher's notes). */
declare module '*.md?raw' {
  const text: string;
  export default text;
}
