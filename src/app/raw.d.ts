/** Vite's `?raw` imports: a file's text, bundled (docs/teachers.md for the teacher's notes). */
declare module '*.md?raw' {
  const text: string;
  export default text;
}
