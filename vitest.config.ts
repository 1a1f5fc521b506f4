import { defineConfig } from 'vitest/config';

export default defineConfig({
  test: {
    include: ['tests/**/*.test.ts'],
    testTimeout: 60_000,
    pool: 'forks',
    // One fork (vitest's default on 2 cores) keeps its loaded modules from file to file: the engine is imported
    // and transformed once, not once per test file (82 against 94 s of CPU for the fast tier, measured together
    // under load). No test file relies on a fresh module state; each builds its own Simulation.
    isolate: false,
  },
});
