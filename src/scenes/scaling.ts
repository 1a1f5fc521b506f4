/**
 * Quasi-static scaling (`scaling` in the scene file; docs/model-decisions.md "Mass scaling and stiffness
 * softening"): the two knobs a DEM user turns to take a longer time step, applied once to the scene's numbers when
 * the materials are read, so that the step itself never knows the run is scaled.
 *
 * - `mass` s_m >= 1: inertial mass scaling. Every density is multiplied by s_m and gravity divided by it, so every
 *   weight (m g), applied load, contact force and stress at rest is what the unscaled scene has, while every
 *   acceleration is s_m times smaller: dt_crit = sqrt(m / k) grows as sqrt(s_m), and so does the time any dynamic
 *   event takes. (Multiplying the densities alone would multiply the weights too: a settled column would press its
 *   walls s_m times harder.) Legitimate while the inertial number I = gamma_dot d sqrt(rho / p) stays small.
 * - `stiffness` s_k in (0, 1]: softening. Every contact stiffness is multiplied by s_k: the materials' normal and
 *   shear stiffnesses, `contactTypes`' ones, Hertz-Mindlin's shear modulus (K_n and K_s at a given overlap scale as
 *   G), the parallel bonds' stiffnesses and the Burgers elements' stiffnesses and viscosities (their relaxation
 *   times C / K kept). dt_crit grows as 1 / sqrt(s_k); overlaps grow as 1 / s_k; strengths (N, Pa), friction and
 *   restitution are kept.
 *
 * The `Scene` the engine keeps is the one the user wrote; `modelScene` gives the numbers the engine computes with.
 */
import type { Material, Scene } from './schema.ts';

export interface Scaling {
  /** s_m >= 1: densities multiplied, gravity divided by it. */
  mass: number;
  /** s_k in (0, 1]: every contact stiffness multiplied by it. */
  stiffness: number;
}

export const NO_SCALING: Scaling = Object.freeze({ mass: 1, stiffness: 1 });

/** The scene's scaling (1 and 1 without the key). */
export function scalingOf(scene: Pick<Scene, 'scaling'>): Scaling {
  return { mass: scene.scaling?.mass ?? 1, stiffness: scene.scaling?.stiffness ?? 1 };
}

export function isScaled(s: Scaling): boolean {
  return s.mass !== 1 || s.stiffness !== 1;
}

/** A material's numbers as the engine uses them; `invert`: the scene's own from the engine's (what the page shows). */
export function scaleMaterial(material: Material, s: Scaling, invert = false): Material {
  const m = invert ? 1 / s.mass : s.mass;
  const k = invert ? 1 / s.stiffness : s.stiffness;
  const out: Material = { ...material, density: material.density * m };
  if (material.normalStiffness !== undefined) out.normalStiffness = material.normalStiffness * k;
  if (material.shearStiffness !== undefined) out.shearStiffness = material.shearStiffness * k;
  if (material.shearModulus !== undefined) out.shearModulus = material.shearModulus * k;
  if (material.burgers !== undefined) {
    const element = (b: NonNullable<Material['burgers']>['normal']) => ({
      maxwellStiffness: b.maxwellStiffness * k, maxwellViscosity: b.maxwellViscosity * k,
      kelvinStiffness: b.kelvinStiffness * k, kelvinViscosity: b.kelvinViscosity * k,
    });
    out.burgers = { normal: element(material.burgers.normal), shear: element(material.burgers.shear) };
  }
  return out;
}

/** Gravity as the engine uses it: divided by s_m (multiplied, to invert). */
export function scaleGravity(gravity: readonly [number, number], s: Scaling, invert = false): [number, number] {
  const m = invert ? s.mass : 1 / s.mass;
  return [gravity[0] * m, gravity[1] * m];
}

/** The scene with the numbers the engine computes with; the scene itself when it is not scaled. */
export function modelScene(scene: Scene): Scene {
  const s = scalingOf(scene);
  if (!isScaled(s)) return scene;
  const k = s.stiffness;
  const type = (t: Scene['contactTypes']['discDisc']) => t === undefined ? undefined : {
    ...t,
    ...(t.normalStiffness !== undefined ? { normalStiffness: t.normalStiffness * k } : {}),
    ...(t.shearStiffness !== undefined ? { shearStiffness: t.shearStiffness * k } : {}),
  };
  const contactTypes: Scene['contactTypes'] = {};
  if (scene.contactTypes.discDisc) contactTypes.discDisc = type(scene.contactTypes.discDisc);
  if (scene.contactTypes.discWall) contactTypes.discWall = type(scene.contactTypes.discWall);
  return {
    ...scene,
    materials: Object.fromEntries(Object.entries(scene.materials).map(([n, m]) => [n, scaleMaterial(m, s)])),
    gravity: scaleGravity(scene.gravity, s),
    contactTypes,
    bonds: scene.bonds.map((b) => b.kind === 'parallel' ? { ...b, normalStiffness: b.normalStiffness * k, shearStiffness: b.shearStiffness * k } : b),
  };
}
