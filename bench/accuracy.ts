/**
 * The work-precision study (issue 14 parts 1, 2 and the data of part 4; `npm run bench:accuracy`): every question
 * of bench/accuracy/ against its knobs, written to docs/speed-vs-error.md with a plot per question in docs/plots
 * and public/plots, and the page's dial in public/plots/dial.json.
 * Options: --smoke (the smoke questions, the reference and one value per knob: tests/validation/bench-smoke.test.ts)
 * --only id,id (those questions)  --out DIR (write DIR/speed-vs-error.md, DIR/plots/ and DIR/dial.json only).
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { flag, option } from './options.ts';
import { IMPACT_QUESTIONS } from './accuracy/impacts.ts';
import { ELASTIC_QUESTIONS } from './accuracy/elastic.ts';
import { GRANULAR_QUESTIONS, NOT_COVERED } from './accuracy/granular.ts';
import { LAB_QUESTIONS } from './accuracy/lab.ts';
import { study, type Question, type Result } from './accuracy/study.ts';
import { dialJson, questionPlot, reportMarkdown } from './accuracy/report.ts';

const smoke = flag('--smoke');
const only = option('--only', '') ? option('--only', '').split(',') : null;
const outDir = option('--out', '') || null;

const ALL: Question[] = [...IMPACT_QUESTIONS, ...ELASTIC_QUESTIONS, ...GRANULAR_QUESTIONS, ...LAB_QUESTIONS];
const questions = ALL.filter((q) => (only ? only.includes(q.id) : smoke ? q.smoke : true));
if (questions.length === 0) throw new Error(`--only: no question named ${only}; there are ${ALL.map((q) => q.id).join(', ')}`);

const docs = outDir === null ? new URL('../docs/', import.meta.url) : pathToFileURL(`${outDir.replace(/\/$/, '')}/`);
const page = outDir === null ? new URL('../public/plots/', import.meta.url) : null;
mkdirSync(new URL('plots/', docs), { recursive: true });
const t0 = performance.now();
const results: Result[] = [];
for (const q of questions) {
  const r = study(q, { smoke, log: (line) => process.stdout.write(`${line}\n`) });
  results.push(r);
  const svg = questionPlot(r);
  writeFileSync(new URL(`plots/${q.id}.svg`, docs), svg);
  if (page) writeFileSync(new URL(`${q.id}.svg`, page), svg);
}
const total = (performance.now() - t0) / 1000;
writeFileSync(new URL('speed-vs-error.md', docs), reportMarkdown(results, smoke || only ? [] : NOT_COVERED, total));
writeFileSync(outDir === null ? new URL('dial.json', page!) : new URL('dial.json', docs), `${JSON.stringify(dialJson(results), null, 1)}\n`);
process.stdout.write(`wrote ${new URL('speed-vs-error.md', docs).pathname} (${(total / 60).toFixed(1)} min)\n`);
