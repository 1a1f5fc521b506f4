/**
 * The scene file, version 1: its zod schema, the one definition of the format. The JSON Schema in
 * `public/scene.schema.json` is generated from it (`npm run schema`) for the Python side and for users; the
 * prose is `docs/scene-format.md`. Every object is strict (unknown keys are errors) and every number finite
 * (zod 4's `z.number()` refuses Infinity and NaN), SI units throughout.
 */
import { z } from 'zod';
import { gradingBound } from './grading.ts';
import { clumpReach, memberInside } from './clump.ts';

export const SCENE_VERSION = 1;
export const MAX_PARTICLES = 1_000_000;
export const MAX_WALLS = 10_000;
export const MAX_CLUMP_MEMBERS = 100;

/**
 * Magnitudes are bounded by 1e100 (and positive sizes below by 1e-100) in any unit system: products and squares
 * of such numbers stay finite and normal in float64, so no valid scene can overflow into Infinity or NaN.
 */
export const MAX_MAGNITUDE = 1e100;
export const MIN_WALL_LENGTH = 1e-40;
export const MIN_POSITIVE = 1e-100;
/** The largest mass scaling and the inverse of the least stiffness scaling (`scaling`): beyond them a run is not a scaled run of the scene but another scene. */
export const MAX_SCALING = 1e12;
const finite = () => z.number().gte(-MAX_MAGNITUDE).lte(MAX_MAGNITUDE);
const positive = (unit: string) => z.number().gt(0).gte(MIN_POSITIVE).lte(MAX_MAGNITUDE).describe(unit);
const nonNegative = (unit: string) => z.number().gte(0).lte(MAX_MAGNITUDE).describe(unit);
const vec2 = z.tuple([finite(), finite()]);
const RESERVED_NAMES = new Set(['__proto__', 'constructor', 'prototype']);
const name = z
  .string()
  .regex(/^[A-Za-z0-9_-]{1,64}$/, 'a name is 1-64 characters of A-Z a-z 0-9 _ -')
  .refine((n) => !RESERVED_NAMES.has(n), 'a reserved name (__proto__, constructor, prototype)');

const burgersElement = z.strictObject({
  maxwellStiffness: positive('N/m: K_m, the seed\'s K_0'),
  maxwellViscosity: positive('N s/m: C_m, the seed\'s c_inf'),
  kelvinStiffness: positive('N/m: K_k, the seed\'s K_1'),
  kelvinViscosity: positive('N s/m: C_k, the seed\'s C_1'),
});

export const materialSchema = z.strictObject({
  density: positive('kg/m^3'),
  normalStiffness: positive('N/m; per body, combined in series (linear law; required there)').optional(),
  shearStiffness: positive('N/m; per body, combined in series (linear law; required there)').optional(),
  friction: nonNegative('Coulomb coefficient mu (-); a contact takes the smaller of its two bodies'),
  restitution: z.number().gt(0).gte(MIN_POSITIVE).lte(1).default(1).describe('e in (0, 1]; a contact takes the smaller'),
  rollingFriction: nonNegative('mu_r of the rolling resistance (-); a contact takes the smaller').default(0),
  cohesion: nonNegative('F_c of contactModel.cohesion "constant" (N): the pull on a contact while it overlaps; a contact takes the smaller; absent: 0').optional(),
  shearModulus: positive('Pa; G of the Hertz-Mindlin law (required there)').optional(),
  poissonRatio: z.number().gte(0).lt(0.5).optional().describe('nu in [0, 0.5) of the Hertz-Mindlin law (required there)'),
  burgers: z
    .strictObject({ normal: burgersElement, shear: burgersElement })
    .optional()
    .describe('Burgers contact (seed eq. 66) for contacts between two materials that both give it (linear law only)'),
});

export const contactModelSchema = z.strictObject({
  normal: z.enum(['linear', 'hertz']).default('linear'),
  tangential: z.enum(['none', 'coulomb']).default('none'),
  damping: z.enum(['none', 'viscous']).default('none'),
  localDamping: z.number().gte(0).lt(1).default(0).describe('alpha of local damping, [0, 1)'),
  rolling: z.enum(['none', 'linear']).default('none').describe('rolling resistance (PFC rrlinear); needs tangential coulomb'),
  cohesion: z.enum(['none', 'constant']).optional().describe('cohesion: "constant" pulls every overlapping contact with its materials\' cohesion F_c (N); absent: none'),
});

const contactTypeSchema = z.strictObject({
  normalStiffness: positive('N/m: K_n of every contact of this type (linear law), instead of the series value').optional(),
  shearStiffness: positive('N/m: K_s of every contact of this type (linear law)').optional(),
  friction: nonNegative('mu of every contact of this type, instead of the smaller of the two bodies').optional(),
  restitution: z.number().gt(0).gte(MIN_POSITIVE).lte(1).optional().describe('e of every contact of this type'),
});
export type ContactType = z.output<typeof contactTypeSchema>;

const discSchema = z.strictObject({
  x: finite().describe('m'),
  y: finite().describe('m'),
  radius: positive('m'),
  angle: finite().default(0).describe('rad'),
  vx: finite().default(0).describe('m/s; initial, or the prescribed velocity'),
  vy: finite().default(0).describe('m/s'),
  spin: finite().default(0).describe('rad/s'),
  motion: z.enum(['free', 'fixed', 'prescribed']).default('free'),
  material: name.optional(),
  load: vec2.optional().describe('N; a constant applied force on a free disc (PFC force-app)'),
});

const groupMotion = {
  vx: finite().default(0).describe('m/s, given to every disc of the group'),
  vy: finite().default(0).describe('m/s'),
  spin: finite().default(0).describe('rad/s'),
};

const listGroup = z.strictObject({
  kind: z.literal('list'),
  material: name,
  discs: z.array(discSchema).max(MAX_PARTICLES),
});

const randomGroup = z.strictObject({
  kind: z.literal('random'),
  material: name,
  count: z.number().int().gte(1).lte(MAX_PARTICLES),
  seed: z.number().int().gte(0).lte(0xffffffff),
  box: z.tuple([finite(), finite(), finite(), finite()]).describe('[xmin, ymin, xmax, ymax] in m'),
  radius: z.tuple([positive('m'), positive('m')]).describe('[rmin, rmax] in m'),
  maxAttempts: z.number().int().gte(1).lte(1_000_000).default(10_000),
  ...groupMotion,
});

const gradingGroup = z.strictObject({
  kind: z.literal('grading'),
  material: name,
  seed: z.number().int().gte(0).lte(0xffffffff),
  box: z.tuple([finite(), finite(), finite(), finite()]).describe('[xmin, ymin, xmax, ymax] in m'),
  curve: z
    .array(z.tuple([positive('m, sieve size (diameter)'), z.number().gte(0).lte(100).describe('% passing by mass')]))
    .min(2)
    .max(100)
    .describe('sieve curve: [diameter, percent passing], diameters ascending, from 0 % to 100 %'),
  porosity: z.number().gt(0).lt(1).optional().describe('target porosity by area in the box: discs placed smaller, then expanded'),
  placementPorosity: z.number().gt(0).lt(1).default(0.75).describe('porosity at which the discs are placed'),
  expansionSteps: z.number().int().gte(1).lte(10_000_000).optional().describe('steps over which the discs grow to their true size (default 2000; only with porosity)'),
  maxAttempts: z.number().int().gte(1).lte(1_000_000).default(10_000),
  ...groupMotion,
});

const latticeFields = {
  material: name,
  origin: vec2.describe('centre of the first disc, m'),
  rows: z.number().int().gte(1).lte(MAX_PARTICLES),
  columns: z.number().int().gte(1).lte(MAX_PARTICLES),
  radius: positive('m'),
  ...groupMotion,
};
const hexagonalGroup = z.strictObject({ kind: z.literal('hexagonal'), ...latticeFields });
const squareGroup = z.strictObject({ kind: z.literal('square'), ...latticeFields });

/** A clump's member disc in body coordinates (docs/model-decisions.md "Clumps"). */
const memberSchema = z.strictObject({ x: finite().describe('m, body frame'), y: finite().describe('m, body frame'), radius: positive('m') });
const members = z.array(memberSchema).min(1).max(MAX_CLUMP_MEMBERS);

const clumpSchema = z.strictObject({
  x: finite().describe('m: where the body frame\'s origin is'),
  y: finite().describe('m'),
  angle: finite().default(0).describe('rad: the body frame\'s angle'),
  vx: finite().default(0).describe('m/s, of the centre of mass'),
  vy: finite().default(0).describe('m/s'),
  spin: finite().default(0).describe('rad/s'),
  members: members.describe('member discs in body coordinates (they may overlap; none inside another)'),
});

const clumpGroup = z.strictObject({ kind: z.literal('clump'), material: name, clumps: z.array(clumpSchema).max(MAX_PARTICLES) });

const randomClumpGroup = z.strictObject({
  kind: z.literal('randomClump'),
  material: name,
  template: members.describe('member discs in body coordinates, copied into every clump'),
  count: z.number().int().gte(1).lte(MAX_PARTICLES),
  seed: z.number().int().gte(0).lte(0xffffffff),
  box: z.tuple([finite(), finite(), finite(), finite()]).describe('[xmin, ymin, xmax, ymax] in m'),
  scale: z.tuple([positive('-'), positive('-')]).default([1, 1]).describe('[s_min, s_max]: each clump scaled by a factor drawn uniformly'),
  maxAttempts: z.number().int().gte(1).lte(1_000_000).default(10_000),
  ...groupMotion,
});

export const particleGroupSchema = z.discriminatedUnion('kind', [listGroup, randomGroup, gradingGroup, hexagonalGroup, squareGroup, clumpGroup, randomClumpGroup]);

const servoSchema = z.strictObject({
  stress: positive('Pa, the compressive stress to hold'),
  gain: positive('m/s per Pa'),
  maxSpeed: positive('m/s'),
});

export const wallSchema = z.strictObject({
  from: vec2.describe('m'),
  to: vec2.describe('m'),
  material: name,
  velocity: vec2.default([0, 0]).describe('m/s, of the pivot'),
  spin: finite().default(0).describe('rad/s about the pivot'),
  pivot: vec2.optional().describe('m; default the midpoint'),
  name: z.string().min(1).max(40).optional().describe('presentation only: the wall\'s name in plots, exports and messages (default from its place: floor, lid, left, right)'),
  servo: servoSchema
    .optional()
    .describe('moves the wall along its left normal to hold the stress (docs/model-decisions.md)'),
});

export const MAX_BONDS = 6_000_000;
const bondScope = {
  gap: nonNegative('m: a pair of free discs whose surfaces are at most this far apart at t = 0 is bonded'),
  materials: z.array(name).min(1).max(1000).optional().describe('both discs must be of one of these materials (default: any)'),
};
const contactBond = z.strictObject({
  kind: z.literal('contact'),
  ...bondScope,
  normalStrength: positive('N: the bond breaks when the tension reaches it'),
  shearStrength: positive('N: the bond breaks when |F_s| reaches it'),
});
const parallelBond = z.strictObject({
  kind: z.literal('parallel'),
  ...bondScope,
  radiusMultiplier: positive('lambda (-): bond half-width lambda * min(R_i, R_j)').default(1),
  normalStiffness: positive('Pa/m: kb_n, stress per displacement'),
  shearStiffness: positive('Pa/m: kb_s'),
  tensileStrength: positive('Pa: sigma_c, breaks when -Fb_n/A + |Mb| Rb/Ib reaches it'),
  shearStrength: positive('Pa: tau_c, breaks when |Fb_s|/A reaches it'),
});
export const bondSchema = z.discriminatedUnion('kind', [contactBond, parallelBond]);

const autoStep = z.strictObject({
  mode: z.literal('auto'),
  fraction: z.number().gt(0).gte(MIN_POSITIVE).lte(1).default(0.8).describe('dt = fraction * dt_crit'),
  every: z.number().int().gte(1).lte(1_000_000).default(10).describe('steps between estimates of dt_crit'),
});
const fixedStep = z.strictObject({
  mode: z.literal('fixed'),
  dt: positive('s'),
  aboveCritical: z.enum(['error', 'warn']).default('error'),
});

const stepsRun = z.strictObject({ steps: z.number().int().gte(1).lte(1e9) });
const equilibriumRun = z.strictObject({
  untilEquilibrium: z.literal(true),
  ratio: z.number().gt(0).gte(MIN_POSITIVE).lt(1).default(1e-5),
  maxSteps: z.number().int().gte(1).lte(1e9),
});

/** A threshold of an end condition: exactly one of `above` (the value exceeds it) or `below` (falls under it). */
const above = (unit: string) => ({ above: finite().describe(`${unit}: ends when the value exceeds it`) });
const below = (unit: string) => ({ below: finite().describe(`${unit}: ends when the value falls under it`) });
const threshold = <T extends z.ZodRawShape>(shape: T, unit: string) => z.union([z.strictObject({ ...shape, ...above(unit) }), z.strictObject({ ...shape, ...below(unit) })]);
/** A wall in a stage: its `name` in the scene file, else its index as a decimal string ("0"). */
const wallRef = z.string().min(1).max(40).describe('a wall: its name, else its index ("0")');
export const DEFAULT_STAGE_MAX_STEPS = 1_000_000;

const stageUntil = z.strictObject({
  steps: z.number().int().gte(1).lte(1e9).optional().describe('the stage\'s steps'),
  time: positive('s of the stage\'s own simulated time').optional(),
  ratio: z.number().gt(0).gte(MIN_POSITIVE).lt(1).optional().describe('the mean unbalanced force ratio below it'),
  wallForce: threshold({ wall: wallRef }, 'N, |F| of the wall').optional(),
  wallDisplacement: z.strictObject({ wall: wallRef, above: positive('m the pivot moved in the stage') }).optional(),
  stress: threshold({ circle: name, component: z.enum(['xx', 'yy', 'xy', 'mean']) }, 'Pa, compression positive').optional(),
  porosity: threshold({ circle: name }, '-').optional(),
  bondsBroken: z.number().int().gte(1).lte(1e9).optional().describe('bonds broken in the stage'),
  peakDrop: z.number().gt(0).lt(1).optional().describe('x: the wall force below (1 - x) of its largest in the stage'),
  peakWall: wallRef.optional().describe('the wall of peakDrop (default the one wall the stage gives a velocity)'),
});

const stageMaterial = z.strictObject({
  friction: nonNegative('mu (-)').optional(),
  rollingFriction: nonNegative('mu_r (-)').optional(),
  restitution: z.number().gt(0).gte(MIN_POSITIVE).lte(1).optional().describe('e in (0, 1]'),
  normalStiffness: positive('N/m').optional(),
  shearStiffness: positive('N/m').optional(),
});

export const stageSchema = z.strictObject({
  name: z.string().min(1).max(64),
  until: stageUntil.optional().describe('the end conditions: any one ends the stage'),
  maxSteps: z.number().int().gte(1).lte(1e9).optional().describe(`the step cap (default ${DEFAULT_STAGE_MAX_STEPS} with until; without until and maxSteps the stage runs no step)`),
  materials: z.record(name, stageMaterial).optional(),
  gravity: vec2.optional().describe('m/s^2'),
  localDamping: z.number().gte(0).lt(1).optional(),
  fraction: z.number().gt(0).gte(MIN_POSITIVE).lte(1).optional().describe('dt = fraction * dt_crit (auto mode)'),
  walls: z.record(wallRef, z.strictObject({ velocity: vec2.optional().describe('m/s'), spin: finite().optional().describe('rad/s'), servo: servoSchema.nullable().optional() })).optional(),
  loads: z.array(z.strictObject({ disc: z.number().int().gte(0).lte(MAX_PARTICLES), force: vec2.describe('N') })).max(100_000).optional(),
  bonds: z.literal('make').optional(),
  record: z.strictObject({ every: z.number().int().gte(1).lte(1e9) }).optional(),
  save: name.optional().describe('with the CLI\'s --save-stages DIR: the state at the stage\'s end to DIR/<save>.json'),
});
export type Stage = z.output<typeof stageSchema>;

const sceneSchemaBase = z
  .strictObject({
    version: z.literal(SCENE_VERSION),
    name: z.string().min(1).max(200),
    description: z.string().max(5000).default(''),
    massModel: z.enum(['disc', 'sphere']).default('disc'),
    thickness: positive('m, of the disc mass model').default(1),
    gravity: vec2.default([0, -9.81]).describe('m/s^2'),
    materials: z.record(name, materialSchema).refine((m) => Object.keys(m).length > 0, 'at least one material'),
    contactModel: contactModelSchema.default({ normal: 'linear', tangential: 'none', damping: 'none', localDamping: 0, rolling: 'none' }),
    contactTypes: z
      .strictObject({ discDisc: contactTypeSchema.optional(), discWall: contactTypeSchema.optional() })
      .default({})
      .describe('parameters per contact type, replacing those the materials give (physics.md "Contact laws")'),
    particles: z.array(particleGroupSchema).min(1).max(10_000),
    walls: z.array(wallSchema).max(MAX_WALLS).default([]),
    periodic: z
      .strictObject({ x: z.tuple([finite(), finite()]).optional(), y: z.tuple([finite(), finite()]).optional() })
      .optional()
      .describe('periodic in x and/or y: [lo, hi] in m (docs/model-decisions.md "Periodic boundaries")'),
    measure: z
      .array(z.strictObject({ name, centre: vec2.describe('m'), radius: positive('m'), label: z.string().min(1).max(60).optional().describe('presentation only: the circle\'s name in the page (default from its place)') }))
      .max(100)
      .default([])
      .describe('measurement circles: porosity, coordination, sliding fraction and stress in every sample'),
    profiles: z
      .array(z.strictObject({
        name: z.string().min(1).max(100),
        stress: z.enum(['xx', 'yy', 'xy']).default('yy').describe('the stress component plotted'),
        surface: finite().describe('m: the height depth is measured down from'),
        points: z.array(z.array(name).min(1).max(20)).min(2).max(100).describe('per point, the circles whose mean it is (depth from the first)'),
        reference: z.strictObject({ label: z.string().min(1).max(100), values: z.array(finite()).describe('Pa, one per point') }).optional(),
      }))
      .max(10)
      .default([])
      .describe('presentation only: stress against depth from the measurement circles, plotted by the page beside a reference curve'),
    view: z
      .strictObject({
        speed: z.enum(['realtime', 'slow', 'slower', 'fast', 'watchable']).optional().describe('the page opens the scene at this speed: real time, slow motion 1/10 or 1/100, as fast as it can, or watchable (the event lasts about 10 s on screen; needs eventDuration) (default real time)'),
        eventDuration: positive('s of simulated time: how long the scene\'s event lasts (a collision, a crack, a discharge); the page\'s "watchable" speed shows it in about 10 s').optional(),
        colourBy: z.enum(['material', 'speed', 'spin', 'stress']).optional().describe('the disc colouring the page opens the scene with (default material)'),
        plots: z.array(z.enum(['energy', 'ratio', 'walls', 'profiles', 'deviator', 'cycles'])).min(1).max(6).optional().describe('the page\'s plots in order of importance (the first two share the first screen with the view); a plot not listed is not shown (default all the scene has); cycles: a staged run\'s loaded discs, their mean vertical displacement at each stage\'s end against the pass (src/lab/repeated-load.ts)'),
      })
      .optional()
      .describe('presentation only: how the page opens the scene (a millisecond collision wants slow motion)'),
    bonds: z.array(bondSchema).max(100).default([]).describe('bond specs (docs/model-decisions.md "Bonds"); the first matching spec bonds a pair'),
    scaling: z
      .strictObject({
        mass: z.number().gte(1).lte(MAX_SCALING).default(1).describe('s_m in [1, 1e12]: inertial mass scaling: every density multiplied by s_m and gravity divided by it (weights kept, dt_crit x sqrt(s_m))'),
        stiffness: z.number().gte(1 / MAX_SCALING).lte(1).default(1).describe('s_k in [1e-12, 1]: softening: every contact stiffness (and Hertz G, parallel-bond and Burgers stiffnesses) multiplied by s_k (dt_crit x 1/sqrt(s_k))'),
      })
      .optional()
      .describe('quasi-static scaling, applied once when the materials are read (docs/model-decisions.md "Mass scaling and stiffness softening")'),
    neighbor: z.strictObject({ skin: nonNegative('m, Verlet skin; 0 rebuilds every step').default(0) }).default({ skin: 0 }),
    guards: z
      .strictObject({
        maxOverlap: z.number().gt(0).gte(MIN_POSITIVE).lt(1).default(0.5).describe('stop when an overlap exceeds this fraction of the smaller radius, below 1 (docs/scene-format.md "Physical bounds")'),
        maxTravel: z.number().gt(0).gte(MIN_POSITIVE).lt(1).default(0.5).describe('stop when a disc would move more than this fraction of its radius in one step, below 1 (no tunnelling)'),
        warnTravel: z.number().gt(0).gte(MIN_POSITIVE).lt(1).default(0.1).describe('warn (once) when a disc moves more than this fraction of its radius in one step'),
        initialOverlap: z.enum(['allow', 'error', 'relax', 'settled']).default('allow').describe('discs overlapping at t = 0: run anyway (warned of when one is deeper than 0.01 of the smaller radius), refuse the scene, push them apart first (capped moves, velocities kept), or run them as a settled assembly\'s contacts (never warned of; what --save-scene writes)'),
        relaxIterations: z.number().int().gte(1).lte(1_000_000).default(1000).describe('most iterations of the "relax" phase'),
        domain: z.tuple([finite(), finite(), finite(), finite()]).optional().describe('[xmin, ymin, xmax, ymax] in m: a disc leaving it stops the run'),
        outside: z.enum(['error', 'remove']).default('error').describe('a disc outside the domain stops the run (error) or is taken out of it and counted (remove)'),
      })
      .default({ maxOverlap: 0.5, maxTravel: 0.5, warnTravel: 0.1, initialOverlap: 'allow', relaxIterations: 1000, outside: 'error' }),
    timeStep: z.discriminatedUnion('mode', [autoStep, fixedStep]).default({ mode: 'auto', fraction: 0.8, every: 10 }),
    run: z.union([stepsRun, equilibriumRun]).default({ steps: 1000 }),
    stages: z.array(stageSchema).min(1).max(100).optional().describe('a staged run (docs/model-decisions.md "Staged runs"); refuses run'),
    record: z
      .strictObject({
        every: z.number().int().gte(1).lte(1e9).default(100),
        particles: z.boolean().default(true),
        energy: z.boolean().default(true),
        walls: z.boolean().default(true),
      })
      .default({ every: 100, particles: true, energy: true, walls: true }),
  });

export const sceneSchema = sceneSchemaBase
  .superRefine((scene, ctx) => {
    const known = new Set(Object.keys(scene.materials));
    if (scene.bonds.length > 0) {
      if (scene.contactModel.normal !== 'linear') ctx.addIssue({ code: 'custom', path: ['bonds'], message: 'bonds need contactModel.normal "linear"' });
      if (scene.guards.outside === 'remove') ctx.addIssue({ code: 'custom', path: ['bonds'], message: 'bonds cannot be combined with guards.outside "remove" (yet)' });
      if (scene.particles.some((g) => g.kind === 'grading' && g.porosity !== undefined)) {
        ctx.addIssue({ code: 'custom', path: ['bonds'], message: 'bonds are made at t = 0, before a radius expansion: relax the assembly, save it (npm run sim -- --save-scene) and bond the saved scene' });
      }
      scene.bonds.forEach((bond, b) => bond.materials?.forEach((m, k) => {
        if (!known.has(m)) ctx.addIssue({ code: 'custom', path: ['bonds', b, 'materials', k], message: `unknown material "${m}"` });
      }));
    }
    if (scene.contactModel.rolling === 'linear' && scene.contactModel.tangential !== 'coulomb') {
      ctx.addIssue({ code: 'custom', path: ['contactModel', 'rolling'], message: 'rolling resistance needs tangential "coulomb" (its stiffness is K_s Rbar^2)' });
    }
    // Each law needs its own material constants (and only those).
    const needs = scene.contactModel.normal === 'hertz' ? (['shearModulus', 'poissonRatio'] as const) : (['normalStiffness', 'shearStiffness'] as const);
    for (const [materialName, material] of Object.entries(scene.materials)) {
      for (const key of needs) {
        if (material[key] === undefined) {
          ctx.addIssue({ code: 'custom', path: ['materials', materialName, key], message: `required by contactModel.normal "${scene.contactModel.normal}"` });
        }
      }
    }
    if (scene.contactModel.normal !== 'linear') {
      for (const type of ['discDisc', 'discWall'] as const) {
        for (const key of ['normalStiffness', 'shearStiffness'] as const) {
          if (scene.contactTypes[type]?.[key] !== undefined) ctx.addIssue({ code: 'custom', path: ['contactTypes', type, key], message: 'a stiffness per contact type needs contactModel.normal "linear"' });
        }
      }
      for (const [materialName, material] of Object.entries(scene.materials)) {
        if (material.burgers) ctx.addIssue({ code: 'custom', path: ['materials', materialName, 'burgers'], message: 'Burgers contacts need contactModel.normal "linear"' });
      }
    }
    const check = (material: string | undefined, path: (string | number)[]) => {
      if (material !== undefined && !known.has(material)) {
        ctx.addIssue({ code: 'custom', path, message: `unknown material "${material}"` });
      }
    };
    let count = 0;
    scene.particles.forEach((group, g) => {
      check(group.material, ['particles', g, 'material']);
      if (group.kind === 'list') {
        count += group.discs.length;
        group.discs.forEach((disc, d) => {
          check(disc.material, ['particles', g, 'discs', d, 'material']);
          if (disc.load !== undefined && disc.motion !== 'free') {
            ctx.addIssue({ code: 'custom', path: ['particles', g, 'discs', d, 'load'], message: 'a driven disc may not carry a load' });
          }
        });
      } else if (group.kind === 'random') {
        count += group.count;
        const [xmin, ymin, xmax, ymax] = group.box;
        const [rmin, rmax] = group.radius;
        if (rmin > rmax) ctx.addIssue({ code: 'custom', path: ['particles', g, 'radius'], message: 'rmin must be <= rmax' });
        if (xmax - xmin < 2 * rmax || ymax - ymin < 2 * rmax) {
          ctx.addIssue({ code: 'custom', path: ['particles', g, 'box'], message: 'the box must be at least 2 rmax wide and high' });
        }
      } else if (group.kind === 'grading') {
        const at = ['particles', g, 'curve'];
        const curve = group.curve;
        let ok = true;
        for (let k = 1; k < curve.length; k++) {
          if (!(curve[k][0] > curve[k - 1][0])) { ctx.addIssue({ code: 'custom', path: [...at, k, 0], message: 'sieve sizes must ascend strictly' }); ok = false; }
          if (curve[k][1] < curve[k - 1][1]) { ctx.addIssue({ code: 'custom', path: [...at, k, 1], message: 'percent passing must not decrease' }); ok = false; }
        }
        if (group.expansionSteps !== undefined && group.porosity === undefined) {
          ctx.addIssue({ code: 'custom', path: ['particles', g, 'expansionSteps'], message: 'only with a target porosity (without one the discs are placed at their true size)' });
        }
        if (curve[0][1] !== 0) { ctx.addIssue({ code: 'custom', path: [...at, 0, 1], message: 'the smallest size must pass 0 %' }); ok = false; }
        if (curve[curve.length - 1][1] !== 100) { ctx.addIssue({ code: 'custom', path: [...at, curve.length - 1, 1], message: 'the largest size must pass 100 %' }); ok = false; }
        const [xmin, ymin, xmax, ymax] = group.box;
        const dmax = curve[curve.length - 1][0];
        if (xmax - xmin < dmax || ymax - ymin < dmax) {
          ctx.addIssue({ code: 'custom', path: ['particles', g, 'box'], message: 'the box must be at least the largest size wide and high' });
          ok = false;
        }
        if (ok) {
          count += gradingBound(group);
        }
      } else if (group.kind === 'clump') {
        group.clumps.forEach((clump, c) => {
          count += clump.members.length;
          checkMembers(clump.members, 1, ['particles', g, 'clumps', c, 'members'], ctx);
        });
      } else if (group.kind === 'randomClump') {
        count += group.count * group.template.length;
        const [smin, smax] = group.scale;
        if (smin > smax) ctx.addIssue({ code: 'custom', path: ['particles', g, 'scale'], message: 's_min must be <= s_max' });
        if (checkMembers(group.template, smax, ['particles', g, 'template'], ctx)) {
          const reach = smax * clumpReach(group.template);
          const [xmin, ymin, xmax, ymax] = group.box;
          if (xmax - xmin < 2 * reach || ymax - ymin < 2 * reach) {
            ctx.addIssue({ code: 'custom', path: ['particles', g, 'box'], message: `the box must be at least 2 reaches of the largest clump wide and high (${2 * reach} m)` });
          }
        }
      } else {
        count += group.rows * group.columns;
      }
      if ((group.kind === 'clump' || group.kind === 'randomClump') && scene.massModel !== 'disc') {
        ctx.addIssue({ code: 'custom', path: ['particles', g], message: 'clumps need massModel "disc" (their mass is the area of the members\' union)' });
      }
    });
    if (scene.particles.some((g) => g.kind === 'clump' || g.kind === 'randomClump')) {
      if (scene.guards.outside === 'remove') ctx.addIssue({ code: 'custom', path: ['guards', 'outside'], message: 'clumps cannot be combined with guards.outside "remove" (yet)' });
      if (scene.guards.initialOverlap === 'relax') ctx.addIssue({ code: 'custom', path: ['guards', 'initialOverlap'], message: 'clumps cannot be combined with "relax" (it moves discs one by one)' });
      if (scene.periodic && (scene.periodic.x || scene.periodic.y)) ctx.addIssue({ code: 'custom', path: ['periodic'], message: 'clumps are not periodic (yet)' });
    }
    if (count > MAX_PARTICLES) {
      ctx.addIssue({ code: 'custom', path: ['particles'], message: `${count} particles: more than the cap of ${MAX_PARTICLES}` });
    }
    const domain = scene.guards.domain;
    if (domain && (domain[2] <= domain[0] || domain[3] <= domain[1])) {
      ctx.addIssue({ code: 'custom', path: ['guards', 'domain'], message: 'xmax must exceed xmin and ymax ymin' });
    }
    if (scene.guards.warnTravel > scene.guards.maxTravel) {
      ctx.addIssue({ code: 'custom', path: ['guards', 'warnTravel'], message: 'must not exceed maxTravel' });
    }
    if (scene.periodic) {
      for (const axis of ['x', 'y'] as const) {
        const span = scene.periodic[axis];
        if (span && !(span[1] > span[0])) ctx.addIssue({ code: 'custom', path: ['periodic', axis], message: 'the upper bound must exceed the lower' });
      }
      if (scene.guards.outside === 'remove') ctx.addIssue({ code: 'custom', path: ['periodic'], message: 'a periodic scene removes no disc (positions wrap)' });
      if (scene.guards.domain && (scene.periodic.x || scene.periodic.y)) ctx.addIssue({ code: 'custom', path: ['periodic'], message: 'a scene periodic in a direction has no domain guard (positions wrap)' });
      if (scene.particles.some((g) => g.kind === 'grading')) ctx.addIssue({ code: 'custom', path: ['periodic'], message: 'grading groups are not periodic: relax the assembly, save it and load it periodic' });
    }
    const circleNames = new Set<string>();
    scene.measure.forEach((circle, c) => {
      if (circleNames.has(circle.name)) ctx.addIssue({ code: 'custom', path: ['measure', c, 'name'], message: `a second circle named "${circle.name}"` });
      circleNames.add(circle.name);
    });
    scene.profiles.forEach((profile, q) => {
      profile.points.forEach((names, k) => names.forEach((n, c) => {
        if (!circleNames.has(n)) ctx.addIssue({ code: 'custom', path: ['profiles', q, 'points', k, c], message: `no measurement circle named "${n}"` });
      }));
      if (profile.reference && profile.reference.values.length !== profile.points.length) {
        ctx.addIssue({ code: 'custom', path: ['profiles', q, 'reference', 'values'], message: `one value per point: ${profile.points.length}, not ${profile.reference.values.length}` });
      }
    });
    if (scene.stages) checkStages(scene, ctx);
    const seen = new Map<string, number>();
    scene.walls.forEach((wall, w) => {
      if (wall.servo && wall.spin !== 0) ctx.addIssue({ code: 'custom', path: ['walls', w, 'spin'], message: 'a servo wall may not spin' });
      check(wall.material, ['walls', w, 'material']);
      // At least MIN_WALL_LENGTH long, so that its squared length is a normal float64 (no 0/0 in contacts).
      if (Math.hypot(wall.to[0] - wall.from[0], wall.to[1] - wall.from[1]) < MIN_WALL_LENGTH) {
        ctx.addIssue({ code: 'custom', path: ['walls', w, 'to'], message: `a wall needs two distinct end points at least ${MIN_WALL_LENGTH} m apart` });
      }
      // The same segment twice (either direction) would double every contact with it.
      const ends = [wall.from.join(','), wall.to.join(',')].sort().join(';');
      const twin = seen.get(ends);
      if (twin !== undefined) ctx.addIssue({ code: 'custom', path: ['walls', w], message: `the same segment as walls.${twin}` });
      else seen.set(ends, w);
    });
  });

/** The index of the wall a stage names (docs/model-decisions.md "Staged runs"): the first with that `name`, else
 *  the index written as a decimal string; -1 for none. */
export function wallIndex(walls: readonly { name?: string }[], ref: string): number {
  const named = walls.findIndex((w) => w.name === ref);
  if (named >= 0) return named;
  return /^(0|[1-9][0-9]*)$/.test(ref) && Number(ref) < walls.length ? Number(ref) : -1;
}

/** The wall `peakDrop` watches: `peakWall`, else the one wall whose velocity the stage sets (-1: none or several). */
export function peakWallIndex(walls: readonly { name?: string }[], stage: Stage): number {
  if (stage.until?.peakWall !== undefined) return wallIndex(walls, stage.until.peakWall);
  const moved = Object.entries(stage.walls ?? {}).filter(([, change]) => change.velocity !== undefined);
  return moved.length === 1 ? wallIndex(walls, moved[0][0]) : -1;
}

/** The stages' rules no field states alone, following the stages in order (what is a servo wall, what spins). */
function checkStages(scene: z.output<typeof sceneSchemaBase>, ctx: z.RefinementCtx): void {
  const stages = scene.stages ?? [];
  const issue = (path: (string | number)[], message: string) => ctx.addIssue({ code: 'custom', path: ['stages', ...path], message });
  const circles = new Set(scene.measure.map((c) => c.name));
  const servo = scene.walls.map((w) => w.servo !== undefined);
  const spin = scene.walls.map((w) => w.spin);
  const names = new Set<string>();
  let making = -1;
  const wallOf = (ref: string, path: (string | number)[]) => {
    const k = wallIndex(scene.walls, ref);
    if (k < 0) issue(path, `no wall named "${ref}"`);
    return k;
  };
  stages.forEach((stage, s) => {
    if (names.has(stage.name)) issue([s, 'name'], `a second stage named "${stage.name}"`);
    names.add(stage.name);
    for (const m of Object.keys(stage.materials ?? {})) if (!(m in scene.materials)) issue([s, 'materials', m], `unknown material "${m}"`);
    if (stage.fraction !== undefined && scene.timeStep.mode !== 'auto') issue([s, 'fraction'], 'the scene has a fixed time step');
    if (stage.bonds === 'make') {
      if (scene.bonds.length === 0) issue([s, 'bonds'], 'the scene lists no bonds to make');
      if (making >= 0) issue([s, 'bonds'], `stage ${making} makes the bonds already`);
      making = s;
    }
    for (const [ref, change] of Object.entries(stage.walls ?? {})) {
      const k = wallOf(ref, [s, 'walls', ref]);
      if (k < 0) continue;
      if (change.servo !== undefined) servo[k] = change.servo !== null;
      if (change.spin !== undefined) spin[k] = change.spin;
      if (servo[k] && (change.velocity !== undefined || change.spin !== undefined)) issue([s, 'walls', ref], 'a servo wall takes no velocity or spin (give "servo": null to end the servo)');
      else if (servo[k] && spin[k] !== 0) issue([s, 'walls', ref, 'servo'], 'a spinning wall cannot be a servo wall (give "spin": 0)');
      if (change.servo === null && change.velocity === undefined) spin[k] = change.spin ?? 0;
    }
    const until = stage.until;
    if (until === undefined) return;
    for (const key of ['wallForce', 'wallDisplacement'] as const) {
      const c = until[key];
      if (c !== undefined) wallOf(c.wall, [s, 'until', key, 'wall']);
    }
    for (const key of ['stress', 'porosity'] as const) {
      const c = until[key];
      if (c !== undefined && !circles.has(c.circle)) issue([s, 'until', key, 'circle'], `no measurement circle named "${c.circle}"`);
    }
    if (until.peakWall !== undefined) wallOf(until.peakWall, [s, 'until', 'peakWall']);
    if (until.peakWall !== undefined && until.peakDrop === undefined) issue([s, 'until', 'peakWall'], 'only with peakDrop');
    else if (until.peakDrop !== undefined && until.peakWall === undefined && peakWallIndex(scene.walls, stage) < 0) {
      issue([s, 'until', 'peakDrop'], 'name the wall (peakWall): the stage does not give exactly one wall a velocity');
    }
  });
}

/** A scene as written in a file (defaults optional). */
export type SceneInput = z.input<typeof sceneSchema>;
/** A validated scene with every default filled in. */
export type Scene = z.output<typeof sceneSchema>;
export type Material = z.output<typeof materialSchema>;
export type MaterialInput = z.input<typeof materialSchema>;
export type BondInput = z.input<typeof bondSchema>;
export type StageInput = z.input<typeof stageSchema>;
export type ParticleGroup = z.output<typeof particleGroupSchema>;
export type Wall = z.output<typeof wallSchema>;
export type Bond = z.output<typeof bondSchema>;

/**
 * No member of a clump may lie within another (docs/model-decisions.md "Clumps": d + r_k <= r_j refused), at
 * `scale`; returns whether the list passed.
 */
function checkMembers(list: readonly { x: number; y: number; radius: number }[], scale: number, path: (string | number)[], ctx: z.RefinementCtx): boolean {
  const inside = memberInside(list, scale);
  if (inside === null) return true;
  ctx.addIssue({ code: 'custom', path: [...path, inside[0]], message: `member ${inside[0]} lies within member ${inside[1]} (it would add nothing to the body): move or remove it` });
  return false;
}
