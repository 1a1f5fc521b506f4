/**
 * CSV writers (pure functions returning strings), shared by the page and the CLI: one frame's particle states,
 * and the histories the page plots (energy ledger, unbalanced force ratio, wall forces) one row per sample.
 * Empty cells stand for undefined values (no ratio without contacts, no ledger when it is off); non-finite
 * numbers are written empty too, so a reader never meets NaN.
 */
import type { EnergyLedger, Sample } from '../engine/simulation.ts';
import type { DiscSnapshot } from './snapshot.ts';

function cell(v: number | null | undefined): string {
  return v === null || v === undefined || !Number.isFinite(v) ? '' : String(v);
}

/** One row per disc. The first nine columns are the trace CSV's (`npm run sim -- --csv`); then radius, material,
 *  stress, and in a scene with clumps the clump id (-1: no member). */
export const PARTICLE_COLUMNS = ['step', 'time', 'id', 'x', 'y', 'angle', 'vx', 'vy', 'spin', 'radius', 'material', 'mean_stress'];

export function particlesCsv(step: number, time: number, d: DiscSnapshot, materialNames: string[] = []): string {
  const clump = d.clump;
  const rows = [(clump ? [...PARTICLE_COLUMNS, 'clump'] : PARTICLE_COLUMNS).join(',')];
  for (let i = 0; i < d.count; i++) {
    const m = d.material ? d.material[i] : undefined;
    const material = m === undefined ? '' : csvText(materialNames[m] ?? String(m));
    rows.push(`${step},${cell(time)},${i},${cell(d.x[i])},${cell(d.y[i])},${cell(d.angle[i])},${cell(d.vx[i])},${cell(d.vy[i])},${cell(d.spin[i])},${cell(d.radius[i])},${material},${d.stress ? cell(d.stress[i]) : ''}${clump ? `,${clump[i]}` : ''}`);
  }
  return rows.join('\n') + '\n';
}

/** A text cell: quoted when it holds a comma, a quote or a line break. */
export function csvText(s: string): string {
  return /[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

/** One sample of the plotted histories: a trace sample's scalars, its ledger and its wall forces. */
export interface HistoryRow extends Pick<Sample, 'step' | 'time' | 'dt' | 'dtCritical' | 'contacts' | 'ratio'> {
  energy: EnergyLedger | null;
  /** N: fx0, fy0, fx1, fy1, ... (force of the discs on each wall) */
  wallForces: ArrayLike<number>;
}

export const ENERGY_KEYS = ['kinetic', 'gravitational', 'strain', 'dashpot', 'slip', 'localDamping', 'boundaryWork', 'residual'] as const;

/** Column names; with `names` (one per wall or platen, e.g. "floor", "upper platen") the force columns carry them
 *  ("floor_fx"), else their index ("wall0_fx"). */
export function historyHeader(wallCount: number, names: readonly string[] = []): string[] {
  const columns = ['step', 'time', 'dt', 'dt_critical', 'contacts', 'ratio', ...ENERGY_KEYS.map((k) => `energy_${k}`)];
  for (let k = 0; k < wallCount; k++) {
    const stem = names[k] ? names[k].toLowerCase().replace(/[^\p{L}\p{N}]+/gu, '_').replace(/^_|_$/g, '') : '';
    const base = stem && names.indexOf(names[k]) === k ? stem : `wall${k}`;
    columns.push(`${base}_fx`, `${base}_fy`);
  }
  return columns;
}

/** One row of the histories' CSV (no line break): the CLI writes them as the run goes. */
export function historyRow(r: HistoryRow, wallCount: number): string {
  const cells = [String(r.step), cell(r.time), cell(r.dt), cell(r.dtCritical), String(r.contacts), cell(r.ratio)];
  for (const k of ENERGY_KEYS) cells.push(cell(r.energy ? r.energy[k] : null));
  for (let k = 0; k < 2 * wallCount; k++) cells.push(cell(r.wallForces[k]));
  return cells.join(',');
}

export function historyCsv(rows: HistoryRow[], wallCount: number, names: readonly string[] = []): string {
  const lines = [historyHeader(wallCount, names).map(csvText).join(',')];
  for (const r of rows) lines.push(historyRow(r, wallCount));
  return lines.join('\n') + '\n';
}
