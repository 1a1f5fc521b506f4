/**
 * A scene as a LAMMPS deck (issue 5: LAMMPS side by side, and the way to scale out): a data file of the discs and
 * an input script with `pair_style granular` (hooke, linear_history tangential, damping coeff_restitution with
 * limit_damping: the same linear spring, Coulomb friction and restitution per material pair, no pull), discs as
 * 2D discs (`set density/disc`, `fix nve/sphere disc`, `fix enforce2d`), walls as `fix wall/gran granular` planes.
 * What LAMMPS cannot express the same way is refused with the field and the reason.
 */
import { activeContactLaws } from '../laws/registry.ts';
import type { Simulation } from '../engine/simulation.ts';
import { MOTION_FIXED, MOTION_FREE, MOTION_PRESCRIBED } from '../scenes/motion.ts';

export class LammpsExportError extends Error {
  constructor(readonly path: string, message: string) {
    super(`${path}: ${message}`);
    this.name = 'LammpsExportError';
  }
}

export interface LammpsDeck {
  data: string;
  input: string;
  /** The time step written (s) and the steps, sampling interval of the thermo output. */
  dt: number;
  steps: number;
  every: number;
}

/** The laws the deck writes (pair gran/hooke/history or granular: linear normal, Coulomb shear, viscous damping). */
const EXPORTED_LAWS = new Set(['normal/linear', 'tangential/coulomb', 'damping/viscous', 'normal/burgers']);

const num = (v: number) => (Object.is(v, -0) ? '0' : String(v));

/** The deck for `sim` as loaded (its discs placed, its dt chosen): `steps` and `every` as the scene's run and record. */
export function lammpsDeck(sim: Simulation, steps: number, every: number): LammpsDeck {
  const scene = sim.scene;
  const refuse = (path: string, why: string): never => { throw new LammpsExportError(path, why); };
  const model = scene.contactModel;
  if (model.normal !== 'linear') refuse('contactModel.normal', 'only the linear law is exported (our Hertz-Mindlin uses G and nu in 2D form)');
  if (model.rolling !== 'none') refuse('contactModel.rolling', "LAMMPS's rolling models (sds) are not PFC's rrlinear");
  if (model.localDamping > 0) refuse('contactModel.localDamping', "LAMMPS has no PFC local damping");
  if (scene.bonds.length > 0) refuse('bonds', 'bonds are not exported (LAMMPS BPM bonds are a different model)');
  if (sim.materials.hasBurgers || sim.wallMaterials.hasBurgers) refuse('materials', 'Burgers contacts have no LAMMPS pair style');
  // Any other law the scene turns on has no LAMMPS counterpart written here (a law added later is refused, not dropped).
  for (const law of activeContactLaws(sim.flags)) {
    if (!EXPORTED_LAWS.has(`${law.role}/${law.name}`)) refuse(`contactModel.${law.enabledBy?.option ?? law.role}`, `the ${law.role} law "${law.name}" has no LAMMPS counterpart in the export`);
  }
  // LAMMPS's fix rigid/small sums its atoms' masses: overlapping members would count their lens twice.
  if (sim.clumps !== null) refuse('particles', 'clumps are not exported (fix rigid/small would count the overlaps of their members twice in the mass and inertia)');
  if (sim.growthEnd > 0) refuse('particles', 'a radius expansion is a phase of our run: relax the assembly, save it with --save-scene, export the saved scene');
  scene.walls.forEach((w, k) => {
    if (w.servo) refuse(`walls.${k}.servo`, 'servo walls are not exported');
    if (w.velocity[0] !== 0 || w.velocity[1] !== 0 || w.spin !== 0) refuse(`walls.${k}.velocity`, 'moving walls are not exported');
    if (w.from[0] !== w.to[0] && w.from[1] !== w.to[1]) refuse(`walls.${k}`, 'only horizontal and vertical walls become LAMMPS planes');
  });
  const d = sim.discs;
  const names = Object.keys(scene.materials);
  const m = names.length;
  // Box: discs and walls with a margin of 10 % and two of the largest radii.
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity, rmax = 0;
  for (let i = 0; i < d.count; i++) {
    x0 = Math.min(x0, d.posX[i] - d.radius[i]); x1 = Math.max(x1, d.posX[i] + d.radius[i]);
    y0 = Math.min(y0, d.posY[i] - d.radius[i]); y1 = Math.max(y1, d.posY[i] + d.radius[i]);
    rmax = Math.max(rmax, d.radius[i]);
  }
  for (const w of scene.walls) {
    x0 = Math.min(x0, w.from[0], w.to[0]); x1 = Math.max(x1, w.from[0], w.to[0]);
    y0 = Math.min(y0, w.from[1], w.to[1]); y1 = Math.max(y1, w.from[1], w.to[1]);
  }
  const mx = 0.1 * (x1 - x0) + 2 * rmax, my = 0.1 * (y1 - y0) + 2 * rmax;
  const t = scene.thickness;
  const data: string[] = [
    `LAMMPS data file from dem2d: ${scene.name.replace(/[\r\n]/g, ' ')}`, '',
    `${d.count} atoms`, `${m} atom types`, '',
    `${num(x0 - mx)} ${num(x1 + mx)} xlo xhi`, `${num(y0 - my)} ${num(y1 + my)} ylo yhi`, '-0.5 0.5 zlo zhi', '',
    'Atoms # sphere', '',
  ];
  for (let i = 0; i < d.count; i++) {
    const rho = scene.materials[names[d.material[i]]].density;
    data.push(`${i + 1} ${d.material[i] + 1} ${num(2 * d.radius[i])} ${num(rho)} ${num(d.posX[i])} ${num(d.posY[i])} 0`);
  }
  data.push('', 'Velocities', '');
  for (let i = 0; i < d.count; i++) data.push(`${i + 1} ${num(d.velX[i])} ${num(d.velY[i])} 0 0 0 ${num(d.angVel[i])}`);
  const disc = scene.massModel === 'disc';
  const restitution = (table: Simulation['materials'], a: number, b: number) => {
    const override = (table === sim.wallMaterials ? scene.contactTypes.discWall : scene.contactTypes.discDisc)?.restitution;
    return override ?? Math.min(scene.materials[names[a]].restitution, scene.materials[names[b]].restitution);
  };
  const pairLaw = (table: Simulation['materials'], a: number, b: number) => {
    const p = a * m + b;
    const kn = table.normalStiffness[p];
    const shear = model.tangential === 'coulomb';
    const ks = table.shearStiffness[p];
    // the pair's restitution (the same beta as ours: LAMMPS's coeff_restitution damping); 1 without damping
    const e = model.damping === 'viscous' ? restitution(table, a, b) : 1;
    const tangential = shear
      ? `tangential linear_history ${num(ks)} ${num(Math.sqrt(ks / kn))} ${num(table.friction[p])}`
      : 'tangential linear_nohistory 0 0';
    return `hooke ${num(kn)} ${num(e)} ${tangential} damping coeff_restitution limit_damping`;
  };
  const input: string[] = [
    `# dem2d -> LAMMPS (npm run export:lammps): ${scene.name.replace(/[\r\n]/g, ' ')}`,
    '# run: lmp -in in.dem2d      on N cores: mpirun -np N lmp -in in.dem2d',
    'dimension 2', 'units si', 'atom_style sphere', 'atom_modify map array', 'boundary f f p', 'comm_modify vel yes',
    'read_data data.dem2d',
  ];
  for (let a = 0; a < m; a++) {
    const rho = scene.materials[names[a]].density;
    // the disc model: m = rho pi R^2 t, a per-area density rho t; the sphere model: the data file's 3D density
    if (disc) input.push(`set type ${a + 1} density/disc ${num(rho * t)}`);
  }
  const skin = Math.max(scene.neighbor.skin, 0.1 * rmax);
  input.push(`neighbor ${num(skin)} bin`, 'neigh_modify delay 0 every 1 check yes', 'pair_style granular');
  for (let a = 0; a < m; a++) for (let b = a; b < m; b++) input.push(`pair_coeff ${a + 1} ${b + 1} ${pairLaw(sim.materials, a, b)}`);
  const free: number[] = [], fixed: number[] = [];
  const moving = new Map<string, number[]>();
  for (let i = 0; i < d.count; i++) {
    if (d.motion[i] === MOTION_FREE) free.push(i + 1);
    else if (d.motion[i] === MOTION_FIXED) fixed.push(i + 1);
    else if (d.motion[i] === MOTION_PRESCRIBED) {
      const key = `${num(d.velX[i])} ${num(d.velY[i])}`;
      if (d.angVel[i] !== 0) refuse('particles', `disc ${i}: a prescribed spin is not exported`);
      moving.set(key, [...(moving.get(key) ?? []), i + 1]);
    }
  }
  const group = (name: string, ids: number[]) => {
    // LAMMPS lines stay short: ids in chunks
    for (let k = 0; k < ids.length; k += 500) input.push(`group ${name} id ${ids.slice(k, k + 500).join(' ')}`);
  };
  group('free', free);
  if (fixed.length > 0) { group('fixed', fixed); input.push('velocity fixed set 0 0 0', 'fix hold fixed setforce 0 0 0'); }
  let g = 0;
  for (const [velocity, ids] of moving) {
    group(`driven${g}`, ids);
    input.push(`fix move${g} driven${g} move linear ${velocity} 0`);
    g++;
  }
  for (let a = 0; a < m; a++) input.push(`group type${a + 1} type ${a + 1}`);
  // Walls as planes, written as a LAMMPS user writes them: two opposite walls of one material on one axis (a box's
  // side walls, its floor and lid) are one `fix wall/gran ... xplane lo hi`, so LAMMPS loops over the discs once for
  // both (the exported deck had one fix per wall: 28 % slower on the 10,000-disc bed, issue 17).
  interface Plane { k: number; axis: 'xplane' | 'yplane'; at: number; lower: boolean; material: number }
  const planes: Plane[] = scene.walls.map((w, k) => {
    const horizontal = w.from[1] === w.to[1];
    const c = horizontal ? w.from[1] : w.from[0];
    let below = 0, above = 0;
    for (let i = 0; i < d.count; i++) ((horizontal ? d.posY[i] : d.posX[i]) > c ? above++ : below++);
    if (above > 0 && below > 0) refuse(`walls.${k}`, 'discs on both sides of a wall: a LAMMPS plane has one');
    return { k, axis: horizontal ? 'yplane' : 'xplane', at: c, lower: above > 0, material: names.indexOf(w.material) };
  });
  const used = new Set<number>();
  for (const p of planes) {
    if (used.has(p.k)) continue;
    used.add(p.k);
    const partner = planes.find((q) => !used.has(q.k) && q.axis === p.axis && q.material === p.material && q.lower !== p.lower
      && (p.lower ? q.at > p.at : q.at < p.at));
    if (partner) used.add(partner.k);
    const lo = p.lower ? p : partner, hi = p.lower ? partner : p;
    const bounds = `${lo ? num(lo.at) : 'NULL'} ${hi ? num(hi.at) : 'NULL'}`;
    const name = partner ? `wall${Math.min(p.k, partner.k)}_${Math.max(p.k, partner.k)}` : `wall${p.k}`;
    for (let a = 0; a < m; a++) {
      input.push(`fix ${name}_${a + 1} type${a + 1} wall/gran granular ${pairLaw(sim.wallMaterials, a, p.material)} ${p.axis} ${bounds}`);
    }
  }
  const [gx, gy] = scene.gravity;
  const gmag = Math.hypot(gx, gy);
  if (gmag > 0) input.push(`fix gravity free gravity ${num(gmag)} vector ${num(gx / gmag)} ${num(gy / gmag)} 0`);
  input.push(
    `fix integrate free nve/sphere${disc ? ' disc' : ''}`, 'fix plane all enforce2d', `timestep ${num(sim.dt)}`,
    'compute translational free ke', 'compute rotational free erotate/sphere',
    'thermo_style custom step time c_translational c_rotational', 'thermo_modify lost warn flush yes format float %.10g',
    `thermo ${every}`, `run ${steps}`,
  );
  return { data: data.join('\n') + '\n', input: input.join('\n') + '\n', dt: sim.dt, steps, every };
}
