/**
 * Many CLI runs in one Node process (tests/crosscheck: one start of Node and tsx instead of one per scene, about
 * 1 s of CPU each): `node --import tsx tests/support/run-traces.ts JOBS.json`, where JOBS.json is a list of argument
 * lists, each exactly what `npm run sim --` would be given. The runs go one after another through the CLI's own
 * `runCli` (the same code path, the same trace files); the last line printed is `@@exit-codes [c0, c1, ...]`.
 */
import { readFileSync } from 'node:fs';
import { runCli } from '../../src/cli/sim.ts';

const jobs = JSON.parse(readFileSync(process.argv[2], 'utf8')) as string[][];
const codes: number[] = [];
for (const args of jobs) codes.push(await runCli(args));
process.stdout.write(`\n@@exit-codes ${JSON.stringify(codes)}\n`);
