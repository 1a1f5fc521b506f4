/**
 * Beverloo's law for the silo question (issue 14 part 1): the rate at several orifice widths in a wider bin, over
 * the seeds, fitted by W = C rho_b sqrt(g) (D - k d)^(3/2) (2D) at the rate question's reference and at two looser
 * time steps of its sweep: what the time step costs in the fitted C (at the reference's k, and with k free); the
 * other knobs' cost in the rate at one width is the rate question's (at a fixed k, C is proportional to the rate).
 */
import { BEVERLOO, beverlooBulkDensity, beverlooRuns, fitBeverloo, fitBeverlooAtK, type BeverlooFit, type BeverlooRun } from './granular.ts';
import { describeSetting } from './report.ts';
import { relativeError, type Question } from './study.ts';

export interface BeverlooSetting { name: string; run: BeverlooRun; free: BeverlooFit; atK: { C: number; sC: number }; error: number; uncertainty: number }
export interface BeverlooResult { rhoB: number; settings: BeverlooSetting[]; seeds: number[] }

const G = 9.81;

/** The looser time steps of the fit (of the rate question's sweep). */
const LOOSER = [0.5, 1];

export function beverlooStudy(silo: Question, log: (line: string) => void): BeverlooResult {
  const seeds = silo.seeds;
  const rhoB = beverlooBulkDensity(seeds);
  const wanted = [{ name: 'reference', setting: silo.reference }, ...LOOSER.map((f) => ({ name: `f = ${f}`, setting: { ...silo.reference, fraction: f } }))];
  const settings: BeverlooSetting[] = [];
  for (const w of wanted) {
    if (settings.some((x) => JSON.stringify(x.run.setting) === JSON.stringify(w.setting))) continue;
    const run = beverlooRuns(w.setting, seeds, log);
    const free = fitBeverloo(run.points, rhoB, G);
    const k = settings[0]?.free.k ?? free.k;
    const atK = fitBeverlooAtK(run.points, k, rhoB, G);
    const ref = settings[0]?.atK ?? atK;
    settings.push({ name: w.name, run, free, atK, error: relativeError(atK.C, ref.C), uncertainty: settings.length ? Math.hypot(atK.sC, ref.sC) / ref.C : 0 });
    log(`Beverloo at ${w.name}: C = ${free.C} +- ${free.sC}, k = ${free.k} +- ${free.sk}; C at k = ${k}: ${atK.C}`);
  }
  return { rhoB, settings, seeds };
}

const p2 = (x: number) => `${(100 * x).toPrecision(2)} %`;

/** The summary row: the cheapest fitted setting within 1, 5, 10 % of the reference's C. */
export function beverlooSummaryRow(b: BeverlooResult): string {
  const ref = b.settings[0];
  const cell = (tol: number) => {
    const ok = b.settings.slice(1).filter((s) => s.error <= tol && s.run.particleSteps < ref.run.particleSteps).sort((x, y) => x.run.particleSteps - y.run.particleSteps)[0];
    const resolution = ref.atK.sC / ref.atK.C;
    const unresolved = resolution > tol ? ` (the fit resolves ${p2(resolution)}, not ${p2(tol)})` : '';
    return ok ? `${describeSetting(ok.run.setting, ref.run.setting)}: ${(ref.run.particleSteps / ok.run.particleSteps).toPrecision(2)}x cheaper (error ${p2(ok.error)} +- ${p2(ok.uncertainty)})${unresolved}` : `only the reference (of the settings fitted)${unresolved}`;
  };
  const res = ref.atK.sC / ref.atK.C;
  // free: the change in C is within the two fits' combined standard error (the seeds cannot tell it from none)
  const free = b.settings.slice(1).filter((s) => s.error <= s.uncertainty).map((s) => describeSetting(s.run.setting, ref.run.setting));
  const notFree = b.settings.slice(1).filter((s) => !(s.error <= s.uncertainty)).map((s) => describeSetting(s.run.setting, ref.run.setting));
  return `| Beverloo's C of the silo (fitted over ${BEVERLOO.diameters.length} orifice widths, at the reference's k) | ${ref.atK.C.toPrecision(6)} (k = ${ref.free.k.toPrecision(3)}) | ${p2(res)} (the fit's standard error) | ${cell(0.01)} | ${cell(0.05)} | ${cell(0.1)} | ${free.join('; ') || '-'} | ${notFree.join('; ') || '-'} |`;
}

export function beverlooSection(b: BeverlooResult): string[] {
  const ref = b.settings[0];
  const d = BEVERLOO.radius[0] + BEVERLOO.radius[1];
  const out = [
    '## Beverloo\'s law: the silo\'s C and k',
    '',
    `${BEVERLOO.count} grains (d = 3-5 mm, mean d = ${d * 1000} mm) settled in a bin ${BEVERLOO.width * 100} cm wide (1.2 widths high: Janssen's saturation), emptied through orifices of ${BEVERLOO.diameters.join(', ')} mean diameters, each over seeds ${b.seeds.join(', ')}: the rate W between ${BEVERLOO.window[0] * 100} % and ${BEVERLOO.window[1] * 100} % of the grains out, fitted by least squares as W^(2/3) = a (D - k d), so that C = a^(3/2) / (rho_b sqrt g) (2D Beverloo: W = C rho_b sqrt(g) (D - k d)^(3/2)); rho_b = ${b.rhoB.toPrecision(4)} kg/m^3, the fills' bulk density (discs' mass in the band 1-7 cm above the floor). The bin meets Nedderman's first condition for a rate free of the walls (width > 2.5 D) at every width, not the second (width > D + 30 d, Mankoc et al. 2007): its C and k include the walls' share. Narrower orifices clog in 2D.`,
    '',
    `- Fit at the rate question's reference (f = ${ref.run.setting.fraction}, no softening, scaling or local damping): **C = ${ref.free.C.toPrecision(3)} +- ${ref.free.sC.toPrecision(2)}, k = ${ref.free.k.toPrecision(3)} +- ${ref.free.sk.toPrecision(2)}** (standard errors of the least squares over ${ref.run.points.length} discharges${ref.run.failed ? `; ${ref.run.failed} clogged or too slow, left out` : ''}; the residual scatter of W^(2/3) is ${p2(ref.free.residual)} of its mean, the seeds' own scatter).`,
    '',
    '| D / d | D (m) | rate, mean of the seeds (kg/s per m) | standard deviation | the fit |',
    '|---|---|---|---|---|',
  ];
  for (const n of BEVERLOO.diameters) {
    const D = n * d, rates = ref.run.points.filter((p) => Math.abs(p.D - D) < 1e-12).map((p) => p.rate);
    const mean = rates.reduce((a, x) => a + x, 0) / rates.length;
    const sd = Math.sqrt(rates.reduce((a, x) => a + (x - mean) ** 2, 0) / Math.max(1, rates.length - 1));
    const fit = ref.free.C * b.rhoB * Math.sqrt(G) * Math.max(0, D - ref.free.k * d) ** 1.5;
    out.push(`| ${n} | ${D.toFixed(4)} | ${mean.toPrecision(4)} | ${sd.toPrecision(2)} | ${fit.toPrecision(4)} |`);
  }
  out.push('', `What the time step costs in C (each setting's discharges refitted; "C at k": with k held at the reference's ${ref.free.k.toPrecision(3)}, the one-parameter fit, and its error against the reference's C at that k, +- the two fits' standard errors combined). At a fixed k, C is proportional to the rate at any one width: the other knobs' cost in C is their cost in the rate (the question above, in its narrower bin).`, '',
    '| setting | C (k free) | k | C at the reference\'s k | error in C | particle-steps per discharge | cheaper by | wall s per discharge |', '|---|---|---|---|---|---|---|---|');
  for (const s of b.settings) out.push(`| ${s === ref ? `the reference (f = ${ref.run.setting.fraction})` : describeSetting(s.run.setting, ref.run.setting)} | ${s.free.C.toPrecision(3)} +- ${s.free.sC.toPrecision(2)} | ${s.free.k.toPrecision(3)} +- ${s.free.sk.toPrecision(2)} | ${s.atK.C.toPrecision(6)} +- ${s.atK.sC.toPrecision(2)} | ${s === ref ? '0' : `${p2(s.error)} +- ${p2(s.uncertainty)}`} | ${s.run.particleSteps.toPrecision(3)} | ${(ref.run.particleSteps / s.run.particleSteps).toPrecision(3)}x | ${s.run.wall.toFixed(2)} |`);
  out.push('');
  return out;
}
