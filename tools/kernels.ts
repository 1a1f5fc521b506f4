/**
 * `npm run kernels`: composes the contact laws of src/laws/ into the engine's contact loops,
 * src/engine/kernels.generated.ts (committed; tests/kernels.test.ts fails when it is stale). Each law's kernels
 * are written once, as small functions (src/laws/law.ts states their conventions); this script pastes their
 * bodies into one flat loop per case, so V8 sees straight-line code (a shared law function that size is not
 * inlined, and cost 15-25 % of the benchmark's speed) while a human edits each law in one place.
 *
 * Loops written: the general disc-disc and disc-wall loops (every law behind the scene's switches, read once
 * per call), and for each combination in COMBINATIONS a disc-disc loop with the switches fixed and the pair-level
 * quantities (those kernels whose inputs are all constant while the candidate list stands: K_n, c_n, mu K_n, ...)
 * hoisted into per-slot constants filled at each rebuild, in two variants (no ledger; ledger and |F| sums).
 * For a team of threads (src/engine/team.ts), a third variant of each disc-disc loop and of the general disc-wall
 * loop (`Rows`): a range of rows, each contact's forces stored in its slot (SlotForces) for the per-disc sums of
 * src/engine/gather.ts; the same kernels pasted, only the template's writes differ.
 * `--check` exits 1 when the committed file differs from what it would write.
 */
import { readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import ts from 'typescript';
import { historyLayout, lawKey, STAGES, type Law, type Stage } from '../src/laws/law.ts';

const root = join(import.meta.dirname, '..');
const lawDir = join(root, 'src', 'laws');
const outFile = join(root, 'src', 'engine', 'kernels.generated.ts');
const lawsFile = join(root, 'src', 'laws', 'index.generated.ts');
const LAW_FILES = readdirSync(lawDir).filter((f) => f.endsWith('.ts') && f !== 'law.ts' && f !== 'registry.ts' && !f.endsWith('.generated.ts')).sort();

/** Every Law exported by a file of src/laws/, in file order (the order of their histories in a slot). */
const ALL: { file: string; name: string; law: Law }[] = [];
for (const file of LAW_FILES) {
  const module = (await import(pathToFileURL(join(lawDir, file)).href)) as Record<string, unknown>;
  for (const [name, value] of Object.entries(module)) {
    const v = value as Partial<Law>;
    if (v !== null && typeof v === 'object' && typeof v.role === 'string' && typeof v.historySize === 'number') ALL.push({ file, name, law: v as Law });
  }
}
const LAW_LIST = ALL.map((a) => a.law);
const isMain = process.argv[1] !== undefined && import.meta.url === pathToFileURL(process.argv[1]).href;
// The registry and the material tables read the law index: write it first (a new law's file is then in it).
if (isMain && !process.argv.includes('--check')) writeFileSync(lawsFile, generateLawIndex());
const { activeContactLaws } = await import('../src/laws/registry.ts');
const { MaterialTable } = await import('../src/engine/materials.ts');

/** The combinations the presets use, each given its own flat loop: the switches on (every other one off). */
const COMBINATION_LIST: { name: string; on: string[] }[] = [
  { name: 'Linear', on: ['linear', 'coulomb', 'viscous'] }, // the pile, the silo, the biaxial samples, ...
  { name: 'LinearRolling', on: ['linear', 'coulomb', 'viscous', 'rolling'] }, // the heap, the sandbox
  { name: 'LinearElastic', on: ['linear'] }, // the chain, the cradle
];

/** The names of the pair tables the laws declare, and MaterialTable's own (checked against the switches). */
function PAIR_TABLE_NAMES(): Set<string> {
  const own = ['normalStiffness', 'shearStiffness', 'friction', 'dampingRatio', 'hertzCoefficient', 'mindlinCoefficient', 'rollingFriction'];
  return new Set([...own, ...LAW_LIST.flatMap((l) => l.parameters.filter((q) => q.pair !== undefined).map((q) => q.name))]);
}

/** The switches: every law's, `pull` (tests only: unclipped contacts) and `ledger` (per step). */
const SWITCHES = [...new Set(ALL.map((a) => a.law.switch).filter((s): s is string => s !== undefined)), 'pull', 'ledger'];
type Switch = string;
for (const s of SWITCHES) if (PAIR_TABLE_NAMES().has(s)) throw new Error(`the switch ${s} has a pair table's name: rename the switch (Law.switch)`);
const COMBINATIONS = COMBINATION_LIST.map((c) => ({
  name: c.name,
  switches: Object.fromEntries(SWITCHES.filter((x) => x !== 'ledger').map((x) => [x, c.on.includes(x)])) as Record<string, boolean>,
}));
const usesHistory = (k: { params: string[] }) => k.params.includes('h');
const ACCUMULATORS = new Set(['strainEnergy', 'dashpotWork', 'slipWork']);
/** Per-contact quantities the loops compute (the template's), always in scope at the kernels. */
const CONTACT = new Set(['delta', 'vn', 'vs', 'dt']);
/** Per-contact quantities computed only when a kernel reads them: disc-disc and disc-wall expressions. */
const LAZY: Record<string, { disc: string; wall: string; pairLevel: boolean }> = {
  rbar: { disc: '(ri * rj) / (ri + rj)', wall: 'ri', pairLevel: true },
  effectiveMass: { disc: '1 / (invMass[i] + invMass[j])', wall: 'mass[i]', pairLevel: true },
  dw: { disc: 'angVel[j] - wi', wall: 'ws - angVel[i]', pairLevel: false },
};

/** The pair tables (index a*M + b) of MaterialTable, found by building one for two materials, and the laws' own
 *  (MaterialTable.lawTables, from their parameters with a `pair` rule). */
const LAW_TABLES = new Set(LAW_LIST.flatMap((l) => l.parameters.filter((q) => q.pair !== undefined).map((q) => q.name)));
const PAIR_TABLES = (() => {
  const m = { density: 1, normalStiffness: 1, shearStiffness: 1, friction: 0.5, restitution: 0.5, rollingFriction: 0 };
  const table = new MaterialTable([m, m] as never);
  return new Set([...Object.entries(table).filter(([, v]) => v instanceof Float64Array && v.length === 4).map(([k]) => k), ...LAW_TABLES]);
})();
/** How the loops reach a pair table. */
const tableRef = (t: string) => (LAW_TABLES.has(t) ? `table.lawTables.${t}` : `table.${t}`);

interface Kernel {
  name: string;
  file: string;
  /** The law descriptor exported by the kernel's file (its history offset's key). */
  law: string;
  stage: Stage;
  /** A conjunction of switches: [name, wanted value]. */
  when: [Switch, boolean][];
  params: string[];
  outputs: string[];
  /** Names declared inside the body (must not shadow an output). */
  locals: string[];
  body: string;
  helpers: string[];
  /** `@after K`: placed after kernel K of the same stage. */
  after: string;
}

/** Every kernel of src/laws/, in stage order, then file order. */
function readKernels(): { kernels: Kernel[]; helperFiles: Map<string, string> } {
  const kernels: Kernel[] = [];
  const helperFiles = new Map<string, string>();
  const files = readdirSync(lawDir).filter((f) => f.endsWith('.ts') && f !== 'law.ts').sort();
  const helpersOf = new Map<string, string[]>();
  for (const file of files) {
    const text = readFileSync(join(lawDir, file), 'utf8');
    const source = ts.createSourceFile(file, text, ts.ScriptTarget.ES2022, true);
    let law = '';
    const helpers: string[] = [];
    for (const node of source.statements) {
      const exported = ts.canHaveModifiers(node) && (ts.getModifiers(node) ?? []).some((m) => m.kind === ts.SyntaxKind.ExportKeyword);
      if (!exported) continue;
      if (ts.isVariableStatement(node)) {
        for (const d of node.declarationList.declarations) {
          if (d.type && d.type.getText(source) === 'Law') law = `${file}:${d.name.getText(source)}`;
        }
      }
      if (!ts.isFunctionDeclaration(node) || !node.name || !node.body) continue;
      const name = node.name.text;
      const tags = ts.getJSDocTags(node);
      const stage = tags.find((t) => t.tagName.text === 'stage');
      if (!stage) { helpers.push(name); continue; }
      const stageName = String(stage.comment ?? '').trim() as Stage;
      if (!STAGES.includes(stageName)) throw new Error(`${file} ${name}: unknown @stage ${stageName}`);
      const whenText = String(tags.find((t) => t.tagName.text === 'when')?.comment ?? '').trim();
      const after = String(tags.find((t) => t.tagName.text === 'after')?.comment ?? '').trim();
      const when: [Switch, boolean][] = whenText === '' ? [] : whenText.split('&&').map((term) => {
        const t = term.trim();
        const negated = t.startsWith('!');
        const s = (negated ? t.slice(1) : t) as Switch;
        if (!SWITCHES.includes(s)) throw new Error(`${file} ${name}: @when names ${s}, not a switch (${SWITCHES.join(', ')})`);
        return [s, !negated];
      });
      const params = node.parameters.map((p) => p.name.getText(source));
      if (params[params.length - 1] !== 'out') throw new Error(`${file} ${name}: a kernel's last parameter is out`);
      const body = node.body.statements.map((s) => s.getFullText(source)).join('').replace(/^\n+/, '');
      const outputs = [...new Set([...body.matchAll(/\bout\.(\w+)/g)].map((m) => m[1]))];
      const locals = [...body.matchAll(/\b(?:const|let)\s+(\w+)/g)].map((m) => m[1]);
      for (const l of locals) if (outputs.includes(l)) throw new Error(`${file} ${name}: the local ${l} shadows an output of the same name`);
      if (/\breturn\b/.test(body)) throw new Error(`${file} ${name}: a kernel does not return (it writes out.*)`);
      kernels.push({ name, file, law, stage: stageName, when, params: params.slice(0, -1), outputs, locals, body, helpers: [], after });
    }
    for (const k of kernels) {
      if (k.file !== file) continue;
      k.law = law;
      if (law === '' && usesHistory(k)) throw new Error(`${file} ${k.name}: a kernel with history in a file without an exported Law`);
    }
    helpersOf.set(file, helpers);
  }
  for (const k of kernels) {
    for (const [file, helpers] of helpersOf) {
      for (const h of helpers) if (new RegExp(`\\b${h}\\(`).test(k.body)) { k.helpers.push(h); helperFiles.set(h, file); }
    }
  }
  kernels.sort((a, b) => STAGES.indexOf(a.stage) - STAGES.indexOf(b.stage));
  for (const k of kernels.filter((x) => x.after !== '')) {
    const to = kernels.findIndex((x) => x.name === k.after);
    if (to < 0 || kernels[to].stage !== k.stage) throw new Error(`${k.file} ${k.name}: @after ${k.after} names no kernel of stage ${k.stage}`);
    if (kernels.indexOf(k) < to) { kernels.splice(kernels.indexOf(k), 1); kernels.splice(kernels.findIndex((x) => x.name === k.after) + 1, 0, k); }
  }
  return { kernels, helperFiles };
}

const { kernels: KERNELS, helperFiles: HELPER_FILES } = readKernels();
const LAWS = [...new Set(KERNELS.map((k) => k.law))].filter((l) => l !== '');
/** The generated code's name of a law's history offset. */
const offsetName = (law: string) => `offset_${law.split(':')[1]}`;

/** A kernel's condition under fixed switches: true (always), false (never), or the remaining terms. */
function condition(k: Kernel, fixed: Partial<Record<Switch, boolean>>): boolean | [Switch, boolean][] {
  const left: [Switch, boolean][] = [];
  for (const [s, v] of k.when) {
    if (fixed[s] === undefined) left.push([s, v]);
    else if (fixed[s] !== v) return false;
  }
  return left.length === 0 ? true : left;
}

const termText = (terms: [Switch, boolean][]) => terms.map(([s, v]) => (v ? s : `!${s}`)).join(' && ');

/** `if (a) ` or '' for a disjunction of kernels' conditions (unconditional if any kernel is). */
function guardOf(conds: (true | [Switch, boolean][])[]): string {
  if (conds.length === 0 || conds.some((c) => c === true)) return '';
  const texts = [...new Set(conds.map((c) => termText(c as [Switch, boolean][])))];
  return `if (${texts.length === 1 ? texts[0] : texts.map((t) => `(${t})`).join(' || ')}) `;
}

interface Plan {
  /** Kernels that run per contact, with their conditions. */
  contact: { k: Kernel; cond: true | [Switch, boolean][] }[];
  /** Kernels hoisted to the per-slot constants (slot mode only). */
  pair: Kernel[];
  /** Pair-level names the contact kernels read from the constants, in slot order. */
  stored: string[];
}

function plan(fixed: Partial<Record<Switch, boolean>>, hoist: boolean): Plan {
  const contact: Plan['contact'] = [];
  const pair: Kernel[] = [];
  const pairLevel = new Set<string>([...PAIR_TABLES, ...Object.keys(LAZY).filter((n) => LAZY[n].pairLevel), ...SWITCHES.filter((s) => s !== 'ledger')]);
  for (const k of KERNELS) {
    const cond = condition(k, fixed);
    if (cond === false) continue;
    const hoistable = hoist && cond === true && !usesHistory(k) && k.params.every((p) => pairLevel.has(p)) && k.outputs.every((o) => !ACCUMULATORS.has(o));
    if (hoistable) { pair.push(k); for (const o of k.outputs) pairLevel.add(o); } else contact.push({ k, cond });
  }
  const produced = new Set(pair.flatMap((k) => k.outputs));
  const stored: string[] = [];
  const pairLazy = (p: string) => hoist && LAZY[p] !== undefined && LAZY[p].pairLevel;
  for (const { k } of contact) for (const p of k.params) if ((produced.has(p) || (hoist && PAIR_TABLES.has(p)) || pairLazy(p)) && !stored.includes(p)) stored.push(p);
  return { contact, pair, stored };
}


/** A kernel's body pasted in place: its history index and its table reads bound, `out.` dropped. */
function paste(k: Kernel, cond: true | [Switch, boolean][], pad: string, tableMode: boolean, historyBase: (law: string) => string): string {
  const lines: string[] = [];
  if (usesHistory(k)) lines.push(`const h = ${historyBase(k.law)};`);
  if (tableMode) for (const p of k.params) if (PAIR_TABLES.has(p)) lines.push(`const ${p} = ${p}Table[p];`);
  const body = reindent(k.body.replace(/\bout\./g, ''));
  const guard = cond === true ? '' : guardOf([cond]);
  return `${pad}${guard}{ // ${k.name} (src/laws/${k.file})\n${[...lines, ...body].map((l) => (l === '' ? '' : `${pad}  ${l}`)).join('\n')}\n${pad}}`;
}

/** The body's lines with their common indentation removed. */
function reindent(body: string): string[] {
  const lines = body.replace(/\s+$/, '').split('\n');
  const widths = lines.filter((l) => l.trim() !== '').map((l) => l.length - l.trimStart().length);
  const cut = Math.min(...widths);
  return lines.map((l) => l.slice(cut));
}

/** A disc-disc contact in touch: the normal, the overlap and its guard (`limit`, m), the kinematics at the point. */
function discKinematics(limit: string): string {
  return `      active[k] = 1;
      contacts++;
      const d = Math.sqrt(d2);
      let nx = 1, ny = 0;
      if (d > 0) { nx = dx / d; ny = dy / d; }
      const delta = sum - d;
      if (delta > ${limit}) {
        if (badDisc < 0) { badDisc = i; badPartner = j; badDepth = delta; }
      }
      const ai = ri - 0.5 * delta;
      const aj = rj - 0.5 * delta;
      const dvx = velX[j] - vxi;
      const dvy = velY[j] - vyi;
      const vn = dvx * nx + dvy * ny;
      const vs = -dvx * ny + dvy * nx - wi * ai - angVel[j] * aj;`;
}

interface LoopSpec {
  name: string;
  partner: 'disc' | 'wall';
  /** Fixed switches (a combination), or none: read from the flags. */
  fixed: Partial<Record<Switch, boolean>>;
  /** Slot constants (combination loops) or table reads (general loops). */
  slots: boolean;
  /** The |F| sum: always, never, or at the caller's request. */
  magnitude: 'always' | 'never' | 'argument';
  /** A team's variant (src/engine/team.ts): the rows first..last-1 only, and each contact's forces stored in its
   *  slot (SlotForces) instead of added to the discs, for a second pass that sums them per disc in a fixed order;
   *  added in place, as the serial loop adds them, to a disc whose sums are all this thread's (`direct`). */
  store?: boolean;
  doc: string;
}

function declareOutputs(contact: Plan['contact'], exclude: Set<string>): string {
  const names: string[] = [];
  for (const { k } of contact) for (const o of k.outputs) if (!ACCUMULATORS.has(o) && !exclude.has(o) && !names.includes(o)) names.push(o);
  return names.length === 0 ? '' : `let ${names.map((n) => `${n} = 0`).join(', ')};`;
}

function loop(spec: LoopSpec, combination?: string): string {
  const wall = spec.partner === 'wall';
  const p = plan(spec.fixed, spec.slots);
  const stages = (names: Stage[]) => p.contact.filter(({ k }) => names.includes(k.stage));
  const lazyUsed = Object.keys(LAZY).filter((n) => p.contact.some(({ k }) => k.params.includes(n)));
  const lawsUsed = [...new Set(p.contact.filter(({ k }) => usesHistory(k)).map(({ k }) => k.law))];
  const switchesRead = SWITCHES.filter((s) => s !== 'ledger' && spec.fixed[s] === undefined && p.contact.some(({ k }) => k.when.some(([w]) => w === s) || k.params.includes(s)));
  const fixedSwitches = SWITCHES.filter((s) => s !== 'ledger' && spec.fixed[s] !== undefined && p.contact.some(({ k }) => k.params.includes(s)));
  const tables = [...new Set(p.contact.flatMap(({ k }) => k.params.filter((x) => PAIR_TABLES.has(x))))].filter((t) => !p.stored.includes(t));
  const historyBase = spec.slots
    ? (law: string) => { const o = combinationOffsets(combination!)[law]; return o === 0 ? 'q' : `q + ${o}`; }
    : (law: string) => `q + ${offsetName(law)}`;
  const stride = spec.slots ? combinationStride(combination!) : -1;
  const store = spec.store === true;
  const out: string[] = [];
  const range = store ? 'first: number, last: number, out: SlotForces, ' : '';
  const args = spec.slots
    ? `discs: DiscState, pairs: PairList, constants: PairConstants, dt: number, ${spec.magnitude === 'argument' ? 'ledger: boolean, magnitude: boolean, ' : ''}${range}totals: ContactTotals`
    : wall
      ? `discs: DiscState, walls: WallState, pairs: PairList, table: MaterialTable, flags: ModelFlags, dt: number, ledger: boolean, ${range}totals: ContactTotals`
      : `discs: DiscState, pairs: PairList, table: MaterialTable, flags: ModelFlags, dt: number, ledger: boolean, ${range}totals: ContactTotals`;
  out.push(`/** ${spec.doc} */`);
  out.push(`export function ${spec.name}(${args}): void {`);
  out.push(`  const { posX, posY, velX, velY, angVel, radius, ${wall ? 'mass, ' : spec.slots ? '' : 'invMass, '}${spec.slots ? '' : 'material, '}${store ? (wall ? '' : 'forceX, forceY, torque ') : 'forceX, forceY, torque, count '}} = discs;`);
  if (store) {
    out.push(wall
      ? '  const slotFx = out.wallFx, slotFy = out.wallFy, slotTorque = out.wallTorque, slotMoment = out.wallMoment, slotLever = out.wallLever;'
      : '  const slotFx = out.fx, slotFy = out.fy, slotTorque = out.torque, slotMoment = out.moment, rowFx = out.rowFx, rowFy = out.rowFy, rowTorque = out.rowTorque, direct = out.direct;');
  }
  out.push(`  const { rowStart, partner, history, normalForce, shearForce, active, sliding } = pairs;`);
  if (spec.slots) out.push(`  const c = constants.values;`);
  else {
    out.push(`  const stride = pairs.layout.stride;`);
    for (const law of lawsUsed) out.push(`  const ${offsetName(law)} = pairs.offsetOf(${law.split(':')[1]});`);
    out.push(`  const m = table.count;`);
    for (const t of tables) out.push(`  const ${t}Table = ${tableRef(t)};`);
    for (const s of switchesRead) out.push(`  const ${s} = flags.${s};`);
    out.push(`  const overlapLimit = flags.overlapLimit;`);
    out.push(`  const burgers = pairs.offsetOf(normalBurgers) >= 0;`);
    out.push(`  const burgersPair = table.burgers;`);
    out.push(`  const burgersParameters = table.burgersParameters;`);
    out.push(`  const offsetBurgers = pairs.offsetOf(normalBurgers), offsetShear = pairs.offsetOf(tangentialCoulomb);`);
  }
  if (spec.slots && spec.magnitude === 'never') out.push(`  const ledger = false;`);
  for (const s of fixedSwitches) out.push(`  const ${s} = ${spec.fixed[s]};`);
  if (wall) {
    out.push(`  const { startX, startY, endX, endY, pivotX, pivotY, velX: wallVX, velY: wallVY, spin, material: wallMaterial } = walls;`);
    if (!store) out.push(`  const wallFX = walls.forceX, wallFY = walls.forceY, wallMoment = walls.moment;`);
  } else if (!spec.slots) {
    out.push(`  const px = discs.periodX, py = discs.periodY, halfX = 0.5 * px, halfY = 0.5 * py;`);
    out.push(`  // Slots of intact contact bonds are skipped (the bond loop computes the bonded contact).`);
    out.push(`  const bonded = pairs.bonded;`);
    out.push(`  const skipBonded = bonded.length > 0;`);
  }
  const sums = p.contact.some(({ k }) => k.outputs.some((o) => ACCUMULATORS.has(o)));
  out.push(`  let contacts = 0${spec.magnitude !== 'never' ? ', forceMagnitude = 0' : ''}${spec.magnitude !== 'never' || sums ? ', dashpotWork = 0, slipWork = 0, strainEnergy = 0' : ''};`);
  out.push(`  let badDisc = -1, badPartner = -1, badDepth = 0;`);
  out.push('');
  const zeroHistory = spec.slots
    ? Array.from({ length: stride }, (_, s) => `history[${stride === 1 ? 'k' : `${stride} * k`}${s ? ` + ${s}` : ''}] = 0;`).join(' ')
    : 'for (let s = k * stride, e = s + stride; s < e; s++) history[s] = 0;';
  const moments = stages(['moment']);
  // A slot that adds nothing to its discs stores what adds nothing: -0 to a sum, +0 from a difference (x + -0 and
  // x - 0 are x for every x, -0 included), so the per-disc pass needs no test (src/engine/gather.ts); only where
  // that pass reads it: a partner summed in place (`direct`) never has its slots read, and the stores of its
  // candidates that do not touch (most of them) were a third of the contact stage's extra cost over the serial loop.
  const nothingStores = `slotFx[k] = -0; slotFy[k] = -0; slotTorque[k] = 0;${moments.length > 0 ? ' slotMoment[k] = -0;' : ''}`;
  const nothing = store && !wall ? `if (direct[j] === 0) { ${nothingStores} } ` : '';
  // a bonded slot, skipped before its partner is read: stored whoever its partner is
  const nothingBonded = store && !wall ? `${nothingStores} ` : '';
  const reset = `if (active[k] !== 0) {
          active[k] = 0;
          normalForce[k] = 0;
          shearForce[k] = 0;
          sliding[k] = 0;
          ${zeroHistory}
        }
        ${nothing}continue;`;
  if (wall) {
    out.push(`${store ? `  for (let i = first; i < last; i++) {
    const begin = rowStart[i], end = rowStart[i + 1];
    if (begin === end) continue;` : `  const rows = pairs.rows;
  for (let n = 0, rowCount = pairs.rowCount; n < rowCount; n++) {
    const i = rows[n];
    const begin = rowStart[i], end = rowStart[i + 1];`}
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const rowMaterial = material[i] * m;
    for (let k = begin; k < end; k++) {
      const w = partner[k];
      const ax = startX[w], ay = startY[w];
      const ex = endX[w] - ax, ey = endY[w] - ay;
      const px = xi - ax, py = yi - ay;
      const length2 = ex * ex + ey * ey;
      let u = (px * ex + py * ey) / length2;
      if (u < 0) u = 0; else if (u > 1) u = 1;
      const dx = ax + u * ex - xi;
      const dy = ay + u * ey - yi;
      const d2 = dx * dx + dy * dy;
      if (d2 > ri * ri) {
        ${reset}
      }
      active[k] = 1;
      contacts++;
      const d = Math.sqrt(d2);
      let nx: number, ny: number;
      if (d > 0) { nx = dx / d; ny = dy / d; }
      else { const l = Math.sqrt(length2); nx = ey / l; ny = -ex / l; }
      const delta = ri - d;
      if (delta > overlapLimit * ri) {
        if (badDisc < 0) { badDisc = i; badPartner = -1 - w; badDepth = delta; }
      }
      const ai = ri - 0.5 * delta;
      const cx = xi + ai * nx, cy = yi + ai * ny;
      const ws = spin[w];
      const rx = cx - pivotX[w], ry = cy - pivotY[w];
      const dvx = wallVX[w] - ws * ry - velX[i];
      const dvy = wallVY[w] + ws * rx - velY[i];
      const vn = dvx * nx + dvy * ny;
      const vs = -dvx * ny + dvy * nx - angVel[i] * ai;
      const p = rowMaterial + wallMaterial[w];
      const q = k * stride;`);
  } else if (spec.slots) {
    out.push(`  for (let i = ${store ? 'first' : '0'}; i < ${store ? 'last' : 'count'}; i++) {
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const vxi = velX[i], vyi = velY[i], wi = angVel[i];
    let fxi = 0, fyi = 0, mi = 0;
    for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
      const j = partner[k];
      const qc = ${p.stored.length + 3} * k;
      const dx = posX[j] - xi;
      const dy = posY[j] - yi;
      const sum = c[qc + ${p.stored.length + 2}];
      const d2 = dx * dx + dy * dy;
      if (d2 > sum * sum) {
        ${reset}
      }
      const ${p.stored.map((n, s) => `${n} = c[qc${s ? ` + ${s}` : ''}]`).join(', ')}, limit = c[qc + ${p.stored.length}], rj = c[qc + ${p.stored.length + 1}];
${discKinematics('limit')}${stride === 0 ? '' : `\n      const q = ${stride === 1 ? 'k' : `${stride} * k`};`}`);
  } else {
    out.push(`  for (let i = ${store ? 'first' : '0'}; i < ${store ? 'last' : 'count'}; i++) {
    const xi = posX[i], yi = posY[i], ri = radius[i];
    const vxi = velX[i], vyi = velY[i], wi = angVel[i];
    const rowMaterial = material[i] * m;
    let fxi = 0, fyi = 0, mi = 0;
    for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
      if (skipBonded && bonded[k] !== 0) ${nothingBonded === '' ? 'continue;' : `{ ${nothingBonded}continue; }`}
      const j = partner[k];
      let dx = posX[j] - xi;
      let dy = posY[j] - yi;
      // minimum image across a periodic boundary (docs/model-decisions.md "Periodic boundaries")
      if (px > 0) { if (dx > halfX) dx -= px; else if (dx < -halfX) dx += px; }
      if (py > 0) { if (dy > halfY) dy -= py; else if (dy < -halfY) dy += py; }
      const rj = radius[j];
      const sum = ri + rj;
      const d2 = dx * dx + dy * dy;
      if (d2 > sum * sum) {
        ${reset}
      }
${discKinematics('overlapLimit * (ri < rj ? ri : rj)')}
      const p = rowMaterial + material[j];
      const q = k * stride;`);
  }
  const pad = '      ';
  // The force on j (on the wall) is F_n n + F_s t, on i its opposite; moments -a_k F_s and the rolling moment.
  const applyForce = store
    ? wall
      ? `slotFx[k] = fx;\n${pad}slotFy[k] = fy;\n${pad}slotTorque[k] = ai * fs;\n${pad}slotLever[k] = rx * fy - ry * fx;`
      : `fxi -= fx;\n${pad}fyi -= fy;\n${pad}mi -= ai * fs;\n${pad}if (direct[j] !== 0) {\n${pad}  forceX[j] += fx;\n${pad}  forceY[j] += fy;\n${pad}  torque[j] -= aj * fs;\n${pad}} else {\n${pad}  slotFx[k] = fx;\n${pad}  slotFy[k] = fy;\n${pad}  slotTorque[k] = aj * fs;\n${pad}}`
    : wall
      ? `forceX[i] -= fx;\n${pad}forceY[i] -= fy;\n${pad}torque[i] -= ai * fs;\n${pad}wallFX[w] += fx;\n${pad}wallFY[w] += fy;\n${pad}wallMoment[w] += rx * fy - ry * fx;`
      : `fxi -= fx;\n${pad}fyi -= fy;\n${pad}mi -= ai * fs;\n${pad}forceX[j] += fx;\n${pad}forceY[j] += fy;\n${pad}torque[j] -= aj * fs;`;
  if (!spec.slots) {
    // A Burgers pair (both materials Burgers): its own law in place of the normal, damping and rolling laws.
    // no rolling moment on a Burgers contact: the stored moment adds nothing (+0 to a wall's sum, never -0)
    const applyB = store
      ? wall
        ? `slotFx[k] = bx;\n${pad}  slotFy[k] = by;\n${pad}  slotTorque[k] = ai * bs;\n${pad}  slotLever[k] = rx * by - ry * bx;\n${pad}  slotMoment[k] = 0;`
        : `fxi -= bx;\n${pad}  fyi -= by;\n${pad}  mi -= ai * bs;\n${pad}  if (direct[j] !== 0) {\n${pad}    forceX[j] += bx;\n${pad}    forceY[j] += by;\n${pad}    torque[j] -= aj * bs;\n${pad}  } else {\n${pad}    slotFx[k] = bx;\n${pad}    slotFy[k] = by;\n${pad}    slotTorque[k] = aj * bs;\n${pad}    slotMoment[k] = -0;\n${pad}  }`
      : wall
        ? `forceX[i] -= bx;\n${pad}  forceY[i] -= by;\n${pad}  torque[i] -= ai * bs;\n${pad}  wallFX[w] += bx;\n${pad}  wallFY[w] += by;\n${pad}  wallMoment[w] += rx * by - ry * bx;`
        : `fxi -= bx;\n${pad}  fyi -= by;\n${pad}  mi -= ai * bs;\n${pad}  forceX[j] += bx;\n${pad}  forceY[j] += by;\n${pad}  torque[j] -= aj * bs;`;
    out.push(`${pad}if (burgers && burgersPair[p] !== 0) {
${pad}  // A Burgers contact (docs/model-decisions.md "Burgers contacts"): its own dashpots, no rolling resistance.
${pad}  burgersStep(history, q + offsetBurgers, offsetShear >= 0 ? q + offsetShear : -1, burgersParameters, 8 * p, delta, vs, dt, frictionOf[p], ledger, burgersOut);
${pad}  const bn = burgersOut[0], bs = burgersOut[1];
${pad}  normalForce[k] = bn;
${pad}  shearForce[k] = bs;
${pad}  sliding[k] = burgersOut[4];
${pad}  const bx = bn * nx - bs * ny;
${pad}  const by = bn * ny + bs * nx;
${pad}  ${applyB}
${pad}  if (ledger) { strainEnergy += burgersOut[2]; dashpotWork += burgersOut[3]; }
${pad}  forceMagnitude += Math.sqrt(bx * bx + by * by);
${pad}  continue;
${pad}}`);
  }
  for (const n of lazyUsed) {
    if (spec.slots && LAZY[n].pairLevel) continue;
    const users = p.contact.filter(({ k }) => k.params.includes(n)).map(({ cond }) => cond);
    const guard = guardOf(users);
    const expr = wall ? LAZY[n].wall : LAZY[n].disc;
    out.push(guard === '' ? `${pad}const ${n} = ${expr};` : `${pad}const ${n} = ${guard.slice(4, -2)} ? ${expr} : 0;`);
  }
  const declared = declareOutputs(p.contact, new Set(p.stored));
  if (declared) out.push(pad + declared);
  // What no included kernel gives (a law the combination leaves out): its neutral value, 0 (c_n without damping,
  // F_s and the slip flag without a shear law).
  const given = new Set<string>([...CONTACT, ...SWITCHES, ...PAIR_TABLES, ...Object.keys(LAZY), ...p.stored, 'history', 'h', ...p.contact.flatMap(({ k }) => k.outputs)]);
  const absent = [...new Set([...p.contact.flatMap(({ k }) => k.params), 'fn', 'fs', 'slides'])].filter((n) => !given.has(n));
  if (absent.length > 0) out.push(`${pad}const ${absent.map((n) => `${n} = 0`).join(', ')};`);
  const pasteAll = (list: Plan['contact']) => { for (const { k, cond } of list) out.push(paste(k, cond, pad, !spec.slots, historyBase)); };
  pasteAll(stages(['normal', 'damping', 'force', 'tangential', 'shearDamping', 'tangentialLedger']));
  out.push(`${pad}normalForce[k] = fn;\n${pad}shearForce[k] = fs;\n${pad}sliding[k] = slides;`);
  out.push(`${pad}const fx = fn * nx - fs * ny;\n${pad}const fy = fn * ny + fs * nx;\n${pad}${applyForce}`);
  if (moments.length > 0) {
    pasteAll(moments);
    const applyMoment = store
      ? wall ? 'slotMoment[k] = moment;' : `if (direct[j] !== 0) torque[j] += moment;\n${pad}  else slotMoment[k] = moment;\n${pad}  mi -= moment;`
      : wall ? `torque[i] -= moment;\n${pad}  wallMoment[w] += moment;` : `torque[j] += moment;\n${pad}  mi -= moment;`;
    out.push(`${pad}${guardOf(moments.map(({ cond }) => cond))}{\n${pad}  ${applyMoment}\n${pad}}`);
  }
  pasteAll(stages(['ledger']));
  if (spec.magnitude === 'always') out.push(`${pad}forceMagnitude += Math.sqrt(fx * fx + fy * fy);`);
  if (spec.magnitude === 'argument') out.push(`${pad}if (magnitude) forceMagnitude += Math.sqrt(fx * fx + fy * fy);`);
  out.push('    }');
  if (!wall) out.push(store ? '    if (direct[i] !== 0) {\n      forceX[i] += fxi;\n      forceY[i] += fyi;\n      torque[i] += mi;\n    } else {\n      rowFx[i] = fxi;\n      rowFy[i] = fyi;\n      rowTorque[i] = mi;\n    }' : '    forceX[i] += fxi;\n    forceY[i] += fyi;\n    torque[i] += mi;');
  out.push('  }');
  out.push('  totals.contacts += contacts;');
  if (spec.magnitude !== 'never') out.push('  totals.forceMagnitude += forceMagnitude;\n  totals.dashpotWork += dashpotWork;\n  totals.slipWork += slipWork;\n  totals.strainEnergy += strainEnergy;');
  out.push(`  if (badDisc >= 0 && totals.overlapDisc < 0) {
    totals.overlapDisc = badDisc;
    totals.overlapPartner = badPartner;
    totals.overlapDepth = badDepth;
  }
}`);
  return out.join('\n');
}

/** A combination's history layout, as the engine lays it out (src/laws/registry.ts contactLayout). */
function combinationLayout(name: string) {
  const combo = COMBINATIONS.find((c) => c.name === name)!;
  return historyLayout(activeContactLaws(combo.switches, LAW_LIST));
}
function combinationOffsets(name: string): Record<string, number> {
  const layout = combinationLayout(name);
  const o: Record<string, number> = {};
  for (const a of ALL) if (layout.offset[lawKey(a.law)] !== undefined) o[`${a.file}:${a.name}`] = layout.offset[lawKey(a.law)];
  return o;
}
const combinationStride = (name: string) => combinationLayout(name).stride;

/** The per-slot constants of a combination: its pair-level kernels run per slot, then R_j, R_i + R_j, the guard. */
function fill(name: string): string {
  const combo = COMBINATIONS.find((c) => c.name === name)!;
  const p = plan(combo.switches, true);
  const lazy = Object.keys(LAZY).filter((n) => LAZY[n].pairLevel && (p.pair.some((k) => k.params.includes(n)) || p.stored.includes(n)));
  const tables = [...new Set([...p.pair.flatMap((k) => k.params), ...p.stored].filter((x) => PAIR_TABLES.has(x)))];
  const n = p.stored.length + 3;
  const lines: string[] = [];
  lines.push(`/** The per-slot constants of ${name}: ${p.stored.join(', ')}, the overlap guard's limit, R_j, R_i + R_j (${n} per slot). */`);
  lines.push(`function fill${name}(discs: DiscState, pairs: PairList, table: MaterialTable, overlapLimit: number, c: Float64Array): void {`);
  lines.push(`  const { radius, ${lazy.includes('effectiveMass') ? 'invMass, ' : ''}material, count } = discs;`);
  lines.push(`  const { rowStart, partner } = pairs;`);
  lines.push(`  const m = table.count;`);
  for (const t of tables) lines.push(`  const ${t}Table = ${tableRef(t)};`);
  for (const s of SWITCHES) if (s !== 'ledger' && p.pair.some((k) => k.params.includes(s))) lines.push(`  const ${s} = ${combo.switches[s]};`);
  lines.push(`  for (let i = 0; i < count; i++) {
    const ri = radius[i];
    const rowMaterial = material[i] * m;
    for (let k = rowStart[i], end = rowStart[i + 1]; k < end; k++) {
      const j = partner[k];
      const rj = radius[j];
      const p = rowMaterial + material[j];`);
  for (const l of lazy) lines.push(`      const ${l} = ${LAZY[l].disc};`);
  const outs: string[] = [];
  for (const k of p.pair) for (const o of k.outputs) if (!outs.includes(o)) outs.push(o);
  if (outs.length) lines.push(`      let ${outs.map((o) => `${o} = 0`).join(', ')};`);
  for (const k of p.pair) lines.push(paste(k, true, '      ', true, () => ''));
  lines.push(`      const qc = ${n} * k;`);
  p.stored.forEach((s, q) => lines.push(`      c[qc${q ? ` + ${q}` : ''}] = ${PAIR_TABLES.has(s) && !outs.includes(s) ? `${s}Table[p]` : s};`));
  lines.push(`      c[qc + ${p.stored.length}] = overlapLimit * (ri < rj ? ri : rj);`);
  lines.push(`      c[qc + ${p.stored.length + 1}] = rj;`);
  lines.push(`      c[qc + ${p.stored.length + 2}] = ri + rj;`);
  lines.push('    }\n  }\n}');
  return lines.join('\n');
}

export function generate(): string {
  const parts: string[] = [];
  const helpers = new Map<string, string[]>();
  for (const k of KERNELS) for (const h of k.helpers) {
    const f = HELPER_FILES.get(h)!;
    if (!helpers.has(f)) helpers.set(f, []);
    if (!helpers.get(f)!.includes(h)) helpers.get(f)!.push(h);
  }
  const lawImports = new Map<string, string[]>();
  for (const law of LAWS) {
    const [file, name] = law.split(':');
    lawImports.set(file, [name]);
  }
  lawImports.set('burgers.ts', [...new Set([...(lawImports.get('burgers.ts') ?? []), 'normalBurgers'])]);
  lawImports.set('tangential-coulomb.ts', [...new Set([...(lawImports.get('tangential-coulomb.ts') ?? []), 'tangentialCoulomb'])]);
  helpers.set('burgers.ts', [...(helpers.get('burgers.ts') ?? []), 'burgersStep']);
  const files = [...new Set([...helpers.keys(), ...lawImports.keys()])].sort();
  const header: string[] = [];
  header.push(`// Generated by \`npm run kernels\` (tools/kernels.ts) from the laws in src/laws/: do not edit; edit a law and
// run it again (tests/kernels.test.ts fails when this file is stale). docs/implementation-notes.md "Contact loops".
/* eslint-disable */`);
  for (const f of files) header.push(`import { ${[...(lawImports.get(f) ?? []), ...(helpers.get(f) ?? [])].join(', ')} } from '../laws/${f}';`);
  parts.push(header.join('\n'));
  parts.push(`import type { DiscState } from './discs.ts';
import type { MaterialTable } from './materials.ts';
import type { PairList } from './contacts.ts';
import type { WallState } from './walls.ts';
import type { ContactTotals, ModelFlags, PairConstants, SlotForces } from './contact-model.ts';

/** Scratch of a Burgers step's results (F_n, F_s, strain, dissipated, slid): see burgersStep. */
const burgersOut = new Float64Array(5);

`);
  // frictionOf: the Burgers hook's friction (the table) — bound per loop.
  const general = (partner: 'disc' | 'wall', store: boolean) => loop({
    name: `${partner === 'disc' ? 'discDiscGeneral' : 'discWallGeneral'}${store ? 'Rows' : ''}`, partner, fixed: {}, slots: false, magnitude: 'always', store,
    doc: store
      ? `${partner === 'disc' ? 'discDiscGeneral' : 'discWallGeneral'} for a team's thread: rows first..last-1, each contact's forces stored in its slot.`
      : partner === 'disc'
        ? 'Every disc-disc contact of any scene: each law behind the scene\'s switches (read once per call).'
        : 'Every disc-wall contact: the same laws, the wall a body of infinite mass and radius, moving rigidly.',
  }).replace('  const m = table.count;', '  const m = table.count;\n  const frictionOf = table.friction;');
  parts.push(general('disc', false));
  parts.push(general('wall', false));
  parts.push(general('disc', true));
  parts.push(general('wall', true));
  for (const combo of COMBINATIONS) {
    const fixed = { ...combo.switches };
    const p = plan(fixed, true);
    const n = p.stored.length + 3;
    parts.push(fill(combo.name));
    parts.push(loop({ name: `discDisc${combo.name}`, partner: 'disc', fixed: { ...fixed, ledger: false }, slots: true, magnitude: 'never', doc: `${combo.name} (${describe(combo.switches)}) disc-disc contacts without the ledger or the |F| sum, from per-slot constants.` }, combo.name));
    parts.push(loop({ name: `discDisc${combo.name}Ledger`, partner: 'disc', fixed, slots: true, magnitude: 'argument', doc: `discDisc${combo.name} with the energy ledger and, when \`magnitude\`, the sum of |F_c|.` }, combo.name));
    parts.push(loop({ name: `discDisc${combo.name}Rows`, partner: 'disc', fixed: { ...fixed, ledger: false }, slots: true, magnitude: 'never', store: true, doc: `discDisc${combo.name} for a team's thread: rows first..last-1, each contact's forces stored in its slot.` }, combo.name));
    const s = combo.switches;
    parts.push(`/** ${combo.name}: whether its loops compute a scene's disc-disc contacts (no bonds, Burgers pairs or periodic boundaries). */
export const ${combo.name.toLowerCase()}Kernel = {
  name: '${combo.name}',
  constantsPerSlot: ${n},
  stride: ${combinationStride(combo.name)},
  applies: (flags: ModelFlags, pairs: PairList, periodic: boolean): boolean =>
    ${SWITCHES.filter((x) => x !== 'ledger').map((x) => (s[x] ? `flags.${x} === true` : `!flags.${x}`)).join(' && ')} && pairs.layout.stride === ${combinationStride(combo.name)} && !pairs.hasBondFlags && !periodic,
  fill: fill${combo.name},
  step: discDisc${combo.name},
  stepLedger: discDisc${combo.name}Ledger,
  rows: discDisc${combo.name}Rows,
  moments: ${s.rolling === true},
};`);
  }
  parts.push(`/** The combinations with their own loops, tried in order. */
export const SPECIALISED = [${COMBINATIONS.map((c) => `${c.name.toLowerCase()}Kernel`).join(', ')}];
`);
  return parts.join('\n\n');
}

function describe(s: Record<string, boolean>): string {
  return Object.entries(s).filter(([, v]) => v).map(([k]) => k).join(', ') || 'nothing';
}

/** src/laws/index.generated.ts: every law of src/laws/, in file order (the registry's list). */
export function generateLawIndex(): string {
  const lines = ['// Generated by `npm run kernels` (tools/kernels.ts): every Law exported by a file of src/laws/, in file order.'];
  lines.push("import type { Law } from './law.ts';");
  for (const file of LAW_FILES) {
    const names = ALL.filter((a) => a.file === file).map((a) => a.name);
    if (names.length > 0) lines.push(`import { ${names.join(', ')} } from './${file}';`);
  }
  lines.push('', `export const ALL_LAWS: readonly Law[] = [${ALL.map((a) => a.name).join(', ')}];`, '');
  return lines.join('\n');
}

/** The committed files' paths and whether they are what `generate` and `generateLawIndex` write now. */
export function generatedFile(): { path: string; stale: boolean } {
  return { path: outFile, stale: readFileSync(outFile, 'utf8') !== generate() || readFileSync(lawsFile, 'utf8') !== generateLawIndex() };
}

if (isMain) {
  if (process.argv.includes('--check')) {
    if (generatedFile().stale) { console.error(`${outFile} or ${lawsFile} is stale: run npm run kernels`); process.exit(1); }
  } else {
    writeFileSync(outFile, generate());
    console.log(`wrote ${lawsFile} and ${outFile}`);
  }
}
