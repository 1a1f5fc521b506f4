/**
 * Live plots (uPlot): the energy ledger, the unbalanced force ratio (log scale) and the force on each wall,
 * against simulation time, from the History rows. Redrawn a few times a second, not per frame; a frozen plot
 * keeps its picture while the history goes on recording. Pure presentation of the worker's numbers: the only
 * arithmetic is the change of gravitational energy since the first row and the magnitude of a wall's force.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { HistoryRow } from '../io/csv.ts';
import { OKABE_ITO } from './colors.ts';
import { format, type Strings } from './i18n/index.ts';

const MAX_WALL_SERIES = 8;

interface PlotSpec {
  series: string[];
  log: boolean;
  columns: (rows: HistoryRow[]) => (number | null)[][];
}

function energySpec(s: Strings): PlotSpec {
  return {
    series: [s.seriesKinetic, s.seriesGravitational, s.seriesStrain, s.seriesDashpot, s.seriesSlip, s.seriesLocal, s.seriesBoundary, s.seriesResidual],
    log: false,
    columns: (rows) => {
      const g0 = rows.find((r) => r.energy)?.energy?.gravitational ?? 0;
      const pick = (f: (e: NonNullable<HistoryRow['energy']>) => number) => rows.map((r) => (r.energy ? f(r.energy) : null));
      return [
        pick((e) => e.kinetic), pick((e) => e.gravitational - g0), pick((e) => e.strain), pick((e) => e.dashpot),
        pick((e) => e.slip), pick((e) => e.localDamping), pick((e) => e.boundaryWork), pick((e) => e.residual),
      ];
    },
  };
}

function ratioSpec(s: Strings): PlotSpec {
  return { series: [s.seriesRatio], log: true, columns: (rows) => [rows.map((r) => (r.ratio !== null && r.ratio > 0 ? r.ratio : null))] };
}

/** Walls first, then platens (groups of driven discs); a history row's wallForces holds them in that order. */
function wallSpec(s: Strings, wallCount: number, platenCount = 0): PlotSpec {
  const walls = Math.min(wallCount, MAX_WALL_SERIES);
  const platens = Math.min(platenCount, MAX_WALL_SERIES);
  const n = walls + platens;
  const offset = (k: number) => (k < walls ? k : wallCount + k - walls);
  return {
    series: Array.from({ length: n }, (_, k) => (k < walls ? format(s.seriesWall, { k }) : format(s.seriesPlaten, { k: k - walls }))),
    log: false,
    columns: (rows) => Array.from({ length: n }, (_, k) => rows.map((r) => Math.hypot(r.wallForces[2 * offset(k)] ?? 0, r.wallForces[2 * offset(k) + 1] ?? 0))),
  };
}

class Plot {
  private chart: uPlot | null = null;
  constructor(private readonly host: HTMLElement, private spec: PlotSpec, private timeLabel: string, private lineWidth: number) {}

  private build(width: number): void {
    this.chart?.destroy();
    this.host.replaceChildren();
    const opts: uPlot.Options = {
      width, height: 170,
      scales: { x: { time: false }, y: this.spec.log ? { distr: 3 } : {} },
      legend: { live: false },
      cursor: { drag: { x: true, y: false } },
      series: [
        { label: this.timeLabel },
        ...this.spec.series.map((label, k) => ({ label, stroke: OKABE_ITO[(k + (this.spec.log ? 4 : 0)) % OKABE_ITO.length], width: this.lineWidth, spanGaps: false })),
      ],
      axes: [
        { label: this.timeLabel, size: 40 },
        { size: 60, values: (_u: uPlot, splits: number[]) => splits.map((v) => (v === null ? '' : this.spec.log || (v !== 0 && (Math.abs(v) < 1e-2 || Math.abs(v) >= 1e5)) ? v.toExponential(0) : String(Number(v.toPrecision(4))))) },
      ],
    };
    this.chart = new uPlot(opts, [[], ...this.spec.series.map(() => [])] as uPlot.AlignedData, this.host);
  }

  reconfigure(spec: PlotSpec, timeLabel: string, lineWidth: number, width: number): void {
    this.spec = spec;
    this.timeLabel = timeLabel;
    this.lineWidth = lineWidth;
    this.build(width);
  }

  update(rows: HistoryRow[]): void {
    if (!this.chart) return;
    const data = [rows.map((r) => r.time), ...this.spec.columns(rows)] as uPlot.AlignedData;
    this.chart.setData(data);
  }

  resize(width: number): void {
    this.chart?.setSize({ width, height: 170 });
  }
}

/** A scene's depth profiles as the page receives them (worker/protocol.ts, `ready`). */
export interface ProfileSpec {
  name: string;
  stress: 'xx' | 'yy' | 'xy';
  depths: number[];
  points: string[][];
  reference: { label: string; values: number[] } | null;
}

const COMPONENT = { xx: 0, xy: 1, yy: 3 } as const;

/**
 * Stress against depth (scene `profiles`): per profile, the mean of each point's measurement circles at the latest
 * frame, and its reference curve (dashed), in kPa against depth in m. Only in a scene with profiles.
 */
class ProfilePlot {
  private chart: uPlot | null = null;
  private depths: number[] = [];
  private profiles: ProfileSpec[] = [];
  constructor(private readonly host: HTMLElement) {}

  configure(strings: Strings, profiles: ProfileSpec[], lineWidth: number, width: number): void {
    this.chart?.destroy();
    this.chart = null;
    this.host.replaceChildren();
    this.profiles = profiles;
    if (profiles.length === 0) return;
    this.depths = [...new Set(profiles.flatMap((p) => p.depths))].sort((a, b) => a - b);
    const series: uPlot.Series[] = [{ label: strings.plotDepth }];
    profiles.forEach((p, k) => {
      const stroke = OKABE_ITO[k % OKABE_ITO.length];
      series.push({ label: format(strings.seriesProfile, { name: p.name }), stroke, width: lineWidth, points: { show: true, size: 7 }, spanGaps: true });
      if (p.reference) series.push({ label: format(strings.seriesProfileReference, { name: p.name, label: p.reference.label }), stroke, width: lineWidth, dash: [6, 4], spanGaps: true });
    });
    this.chart = new uPlot({
      width, height: 220,
      scales: { x: { time: false } },
      legend: { live: false },
      series,
      axes: [{ label: strings.plotDepth, size: 40 }, { size: 60 }],
    }, [this.depths, ...series.slice(1).map(() => this.depths.map(() => null))] as uPlot.AlignedData, this.host);
  }

  update(measurements: readonly { name: string; stress: readonly number[] }[]): void {
    if (!this.chart || measurements.length === 0) return;
    const stress = new Map(measurements.map((m) => [m.name, m.stress]));
    const columns: (number | null)[][] = [];
    for (const p of this.profiles) {
      const c = COMPONENT[p.stress];
      const at = (depth: number, values: (k: number) => number | null) => {
        const k = p.depths.indexOf(depth);
        return k < 0 ? null : values(k);
      };
      columns.push(this.depths.map((depth) => at(depth, (k) => {
        const names = p.points[k];
        let sum = 0;
        for (const n of names) { const s = stress.get(n); if (!s) return null; sum += s[c]; }
        return sum / names.length / 1e3;
      })));
      if (p.reference) columns.push(this.depths.map((depth) => at(depth, (k) => p.reference!.values[k] / 1e3)));
    }
    this.chart.setData([this.depths, ...columns] as uPlot.AlignedData);
  }

  resize(width: number): void {
    this.chart?.setSize({ width, height: 220 });
  }
}

export class Plots {
  frozen = false;
  private readonly energy: Plot;
  private readonly ratio: Plot;
  private readonly walls: Plot;
  private wallCount = 0;
  private platenCount = 0;
  private strings: Strings;
  private lineWidth = 1.5;

  private readonly profiles: ProfilePlot;
  private profileSpecs: ProfileSpec[] = [];

  constructor(private readonly hosts: { energy: HTMLElement; ratio: HTMLElement; walls: HTMLElement; profiles: HTMLElement }, strings: Strings, private readonly widthOf: () => number) {
    this.strings = strings;
    this.profiles = new ProfilePlot(hosts.profiles);
    this.energy = new Plot(hosts.energy, energySpec(strings), strings.plotTime, this.lineWidth);
    this.ratio = new Plot(hosts.ratio, ratioSpec(strings), strings.plotTime, this.lineWidth);
    this.walls = new Plot(hosts.walls, wallSpec(strings, 0), strings.plotTime, this.lineWidth);
    this.rebuild();
  }

  /** Rebuilds the three charts: a new language, a new wall count, projector line widths. */
  configure(strings: Strings, wallCount: number, projector: boolean, platenCount = this.platenCount, profiles = this.profileSpecs): void {
    this.strings = strings;
    this.profileSpecs = profiles;
    this.wallCount = wallCount;
    this.platenCount = platenCount;
    this.lineWidth = projector ? 3 : 1.5;
    this.rebuild();
  }

  private rebuild(): void {
    const w = this.widthOf();
    const s = this.strings;
    this.energy.reconfigure(energySpec(s), s.plotTime, this.lineWidth, w);
    this.ratio.reconfigure(ratioSpec(s), s.plotTime, this.lineWidth, w);
    this.walls.reconfigure(wallSpec(s, this.wallCount, this.platenCount), s.plotTime, this.lineWidth, w);
    this.profiles.configure(s, this.profileSpecs, this.lineWidth, w);
  }

  /** The depth profiles from the latest frame's measurement circles. */
  updateProfiles(measurements: readonly { name: string; stress: readonly number[] }[]): void {
    if (this.frozen || this.profileSpecs.length === 0) return;
    this.profiles.update(measurements);
  }

  update(rows: HistoryRow[], force = false): void {
    if (this.frozen && !force) return;
    this.energy.update(rows);
    this.ratio.update(rows);
    if (this.wallCount + this.platenCount > 0) this.walls.update(rows);
  }

  resize(): void {
    const w = this.widthOf();
    this.energy.resize(w);
    this.ratio.resize(w);
    this.walls.resize(w);
    this.profiles.resize(w);
  }
}
