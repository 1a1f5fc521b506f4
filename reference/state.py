"""The data the reference passes around: the scene's constants and the state of one instant.

Everything is an immutable dataclass of float64 / int64 NumPy arrays. A step reads a `Scene` and a `State`
and returns a new `State` (see `step.py`); nothing is changed in place, so a state can be kept and re-run.

Conventions (physics.md, docs/model-decisions.md): SI units, y up, compression positive; velocities and spins in
a `State` are at t - dt/2 (central differences), positions, angles and wall geometry at t.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Materials:
    """Per-material constants, indexed by material id (the order of `scene.materials` in the file)."""

    names: tuple[str, ...]
    density: np.ndarray  # kg/m^3, > 0
    normal_stiffness: np.ndarray  # N/m, > 0 (per body; a contact combines two in series); linear law; NaN if absent
    shear_stiffness: np.ndarray  # N/m, > 0; linear law; NaN if absent
    friction: np.ndarray  # mu >= 0
    restitution: np.ndarray  # e in (0, 1]
    shear_modulus: np.ndarray  # G, Pa, > 0; Hertz-Mindlin; NaN if absent
    poisson_ratio: np.ndarray  # nu in [0, 0.5); Hertz-Mindlin; NaN if absent
    rolling_friction: np.ndarray | None = None  # mu_r >= 0 (rolling resistance; default 0); None: all 0
    # Burgers contacts (docs/model-decisions.md "Burgers contacts"): per material (M, 8) the normal K_m, C_m, K_k,
    # C_k then the shear K_m, C_m, K_k, C_k (N/m, N s/m); a row of NaN for a material without `burgers`. None when
    # no material of the scene gives `burgers`.
    burgers: np.ndarray | None = None
    cohesion: np.ndarray | None = None  # F_c (N) >= 0 of contactModel.cohesion "constant"; None: all 0

    @property
    def has_burgers(self) -> np.ndarray:
        """(M,) bool: the material gives `burgers`."""
        if self.burgers is None:
            return np.zeros(len(self.names), dtype=bool)
        return ~np.isnan(self.burgers[:, 0])


# the columns of Materials.burgers and of a contact's Burgers parameters
BURGERS_KEYS = ("maxwellStiffness", "maxwellViscosity", "kelvinStiffness", "kelvinViscosity")


@dataclass(frozen=True)
class ContactType:
    """Values of `contactTypes.discDisc` or `.discWall` (docs/model-decisions.md "Contacts", "Per contact type"):
    each given one replaces, for every contact of that type, the value the materials give; None: not given."""

    normal_stiffness: float | None = None  # K_n (N/m), linear law only
    shear_stiffness: float | None = None  # K_s (N/m), linear law only
    friction: float | None = None  # mu
    restitution: float | None = None  # e


@dataclass(frozen=True)
class ContactTypes:
    disc_disc: ContactType = ContactType()
    disc_wall: ContactType = ContactType()


@dataclass(frozen=True)
class TimeStepSettings:
    mode: str  # "auto" | "fixed"
    fraction: float = 0.8  # auto: dt = fraction * dt_crit, in (0, 1]
    every: int = 10  # auto: re-estimate dt_crit every `every` steps
    dt: float = 0.0  # fixed: s
    above_critical: str = "error"  # fixed: "error" | "warn"


@dataclass(frozen=True)
class RunSettings:
    until_equilibrium: bool = False
    steps: int = 1000  # plain run: number of steps; equilibrium run: maxSteps
    ratio: float = 1e-5  # equilibrium threshold on the mean unbalanced force ratio


@dataclass(frozen=True)
class RecordSettings:
    every: int = 100
    particles: bool = True
    energy: bool = True
    walls: bool = True


@dataclass(frozen=True)
class GuardSettings:
    """The step guards (docs/model-decisions.md "Guards"): fractions of a radius, and the domain box or None."""

    max_overlap: float = 0.5
    max_travel: float = 0.5
    warn_travel: float = 0.1
    initial_overlap: str = "allow"  # "allow" | "error" | "relax"
    relax_iterations: int = 1000  # "relax": at most this many iterations (docs "Relaxing initial overlaps")
    domain: tuple[float, float, float, float] | None = None
    outside: str = "error"  # "error" | "remove": a disc outside the domain stops the run, or leaves it


class SimulationError(RuntimeError):
    """A guard stopped the run; `kind` is "non-finite" | "overlap" | "travel" | "domain", `step` the step whose
    state is kept (nothing of it has moved)."""

    def __init__(self, kind: str, step: int, disc: int, message: str):
        super().__init__(message)
        self.kind = kind
        self.step = step
        self.disc = disc
        # the bond breaks of the stopping step (evaluated in stage 2, before the guards): they stay booked
        self.bond_breaks: tuple = ()


@dataclass(frozen=True)
class Bonds:
    """The bonds of a scene (docs/model-decisions.md "Bonds"), made at load, numbered in (i, j) order (i < j,
    both free discs). Per bond (B,): a contact bond (`parallel` False) or a parallel bond (True).

    Contact bond: `delta0` = min(delta at t = 0, 0); `normal_strength` F_nc (N), `shear_strength` F_sc (N); its
    K_n, K_s, c_n, c_s and mu are the pair's, as for a contact. Parallel bond: `normal_strength` sigma_c (Pa),
    `shear_strength` tau_c (Pa), kb_n, kb_s (Pa/m), Rb = lambda min(R_i, R_j), A = 2 Rb T, Ib = 2/3 Rb^3 T (T the
    scene's thickness); the fields that do not apply to a bond's kind hold 0.
    """

    i: np.ndarray  # int64
    j: np.ndarray  # int64
    parallel: np.ndarray  # bool
    delta0: np.ndarray  # m (contact bonds)
    normal_strength: np.ndarray  # F_nc (N) | sigma_c (Pa)
    shear_strength: np.ndarray  # F_sc (N) | tau_c (Pa)
    normal_stiffness: np.ndarray  # kb_n (Pa/m), parallel bonds
    shear_stiffness: np.ndarray  # kb_s (Pa/m), parallel bonds
    radius: np.ndarray  # Rb (m)
    area: np.ndarray  # A (m^2)
    inertia: np.ndarray  # Ib (m^4)

    @property
    def count(self) -> int:
        return int(self.i.shape[0])


@dataclass(frozen=True)
class BondState:
    """What the bonds store from step to step (B,): intact or broken for good, and the incremental forces.
    Contact bonds: `shear` is the elastic F_s (N); parallel bonds: `normal` Fb_n (N, compression positive),
    `shear` Fb_s (N), `moment` Mb (N m). All start at 0, intact."""

    intact: np.ndarray  # bool
    shear: np.ndarray
    normal: np.ndarray
    moment: np.ndarray


@dataclass(frozen=True)
class Growth:
    """The radius expansion of the graded assemblies with a target porosity (docs/model-decisions.md "Graded
    assemblies"), per disc (N,): a disc of such a group starts (t = 0) at its placement radius r' (`Scene.radius`) and
    takes R = r' + (r - r') n / N_e at the start of step n < N_e, exactly r (`final`) from n = N_e on; its mass and
    moment of inertia follow R (density fixed). Other discs have steps 0 and final = their radius.
    `ledger_start`: the step at which the energy ledger starts (the largest N_e)."""

    start: np.ndarray  # r' (m)
    final: np.ndarray  # r (m)
    steps: np.ndarray  # int64 N_e of the disc's group; 0: no expansion
    density: np.ndarray  # kg/m^3 of each disc's material
    ledger_start: int

    @property
    def growing(self) -> np.ndarray:
        return self.steps > 0


@dataclass(frozen=True)
class Periodic:
    """Periodic boundaries (docs/model-decisions.md "Periodic boundaries"): the period [lo, hi) of each periodic
    direction, None for a direction that is not periodic. L = hi - lo (float64)."""

    x: tuple[float, float] | None = None
    y: tuple[float, float] | None = None

    def bounds(self, axis: int) -> tuple[float, float] | None:
        return self.x if axis == 0 else self.y

    def length(self, axis: int) -> float | None:
        bounds = self.bounds(axis)
        return None if bounds is None else bounds[1] - bounds[0]

    @property
    def any(self) -> bool:
        return self.x is not None or self.y is not None


@dataclass(frozen=True)
class Clumps:
    """The clumps of a scene (docs/model-decisions.md "Clumps"): rigid bodies b = 0..B-1 made of member discs with
    consecutive ids. Per disc (N,): its clump id (-1 for a disc that is no member), its body-frame offset
    o_k = p_k - c from the body's centre of mass (m; rows of 0 for the others) and its reach
    rho_k = |o_k| + r_k (m; 0 for the others). Per body (B,): its first member and member count, its mass
    m = rho T A and moment of inertia I = rho T J (kg, kg m^2; A, J of the members' union), and its state at t = 0
    (centre of mass X, Y; angle theta; velocity V and spin w taken as those at -dt/2)."""

    body: np.ndarray  # (N,) int64
    offset: np.ndarray  # (N, 2) m
    reach: np.ndarray  # (N,) m
    first: np.ndarray  # (B,) int64
    count: np.ndarray  # (B,) int64
    mass: np.ndarray  # (B,) kg
    inertia: np.ndarray  # (B,) kg m^2
    position0: np.ndarray  # (B, 2) m
    angle0: np.ndarray  # (B,) rad
    velocity0: np.ndarray  # (B, 2) m/s
    spin0: np.ndarray  # (B,) rad/s

    @property
    def body_count(self) -> int:
        return int(self.first.shape[0])

    @property
    def member(self) -> np.ndarray:
        return self.body >= 0


@dataclass(frozen=True)
class ClumpState:
    """The bodies' state at one instant (docs "Clumps", "Members: rigid motion from the body"): centre of mass
    (B, 2) and angle (B,) at t, velocity (B, 2) and spin (B,) at t - dt/2. The members' disc state is a function of
    it (clumps.member_state)."""

    position: np.ndarray
    angle: np.ndarray
    velocity: np.ndarray
    spin: np.ndarray


@dataclass(frozen=True)
class Scene:
    """Constants of a run, built from a validated scene file by `scene.build_scene`."""

    name: str
    description: str
    mass_model: str  # "disc" | "sphere"
    thickness: float  # m (disc mass model only)
    gravity: np.ndarray  # (2,) m/s^2
    materials: Materials
    normal: str  # "linear" | "hertz" (Hertz-Mindlin)
    tangential: str  # "none" | "coulomb"
    damping: str  # "none" | "viscous"
    local_damping: float  # alpha in [0, 1)
    skin: float  # m; the reference finds contacts exactly every step, so it only records it
    # discs (N)
    radius: np.ndarray  # m
    mass: np.ndarray  # kg (also for driven discs, which use 1/m = 0 in contacts)
    inertia: np.ndarray  # kg m^2
    inv_mass: np.ndarray  # 1/kg, 0 for driven discs
    inv_inertia: np.ndarray  # 1/(kg m^2), 0 for driven discs
    disc_material: np.ndarray  # int64 material id
    driven: np.ndarray  # bool: fixed or prescribed
    # walls (W)
    wall_from0: np.ndarray  # (W, 2) m, at t = 0
    wall_to0: np.ndarray  # (W, 2) m, at t = 0
    wall_pivot0: np.ndarray  # (W, 2) m, at t = 0
    wall_velocity: np.ndarray  # (W, 2) m/s
    wall_spin: np.ndarray  # (W,) rad/s
    wall_material: np.ndarray  # int64 material id
    # initial kinematics (velocity is v(-dt/2); driven discs: their prescribed velocity, zero when fixed)
    position0: np.ndarray  # (N, 2)
    angle0: np.ndarray
    velocity0: np.ndarray  # (N, 2)
    spin0: np.ndarray
    time_step: TimeStepSettings
    run: RunSettings
    record: RecordSettings
    dt_critical0: float  # critical time step of the initial positions (s; inf without a free disc)
    warnings: tuple[str, ...] = ()
    guards: GuardSettings = GuardSettings()
    removed: np.ndarray | None = None  # (N,) bool, set only on a step's effective scene: discs out of the run
    rolling: str = "none"  # "none" | "linear" (rolling resistance, PFC's rrlinear; needs tangential "coulomb")
    cohesion: str = "none"  # "none" | "constant" (docs/model-decisions.md "Cohesion"; reference/cohesion.py)
    # servo-controlled walls (docs/model-decisions.md "Servo-controlled walls"); None: no servo wall in the scene.
    # Per wall (W,): servo or not, and its target stress s (Pa), gain G (m/s per Pa), max speed (m/s); 0 if not servo
    wall_servo: np.ndarray | None = None
    wall_servo_stress: np.ndarray | None = None
    wall_servo_gain: np.ndarray | None = None
    wall_servo_max_speed: np.ndarray | None = None
    # bonds (docs/model-decisions.md "Bonds"): None when the scene lists no bond spec; else the bonds made at load
    # (possibly none). The trace has its `bonds` / `bondBreaks` keys exactly when this is not None.
    bonds: Bonds | None = None
    # measurement circles (docs/model-decisions.md "Measurement circles"), in list order; empty without circles (the
    # samples then have no `measurements` key)
    measure_names: tuple[str, ...] = ()
    measure_centre: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # (M, 2) m
    measure_radius: np.ndarray = field(default_factory=lambda: np.zeros(0))  # (M,) m, > 0
    # graded assemblies with a radius expansion (docs/model-decisions.md "Graded assemblies"); None without one
    growth: Growth | None = None
    # the report of each grading group (the trace header's `assemblies`), in group order; empty without one
    assemblies: tuple[dict, ...] = ()
    # parameters per contact type (docs/model-decisions.md "Contacts"); all None without `contactTypes`
    contact_types: ContactTypes = ContactTypes()
    # guards.initialOverlap "relax" (docs/model-decisions.md "Relaxing initial overlaps"): the trace summary's
    # {"iterations", "before", "after"}; None for a scene without "relax"
    relax: dict | None = None
    # periodic boundaries (docs/model-decisions.md "Periodic boundaries"); None for a scene without `periodic` (the
    # trace then has no `images`)
    periodic: Periodic | None = None
    # `scaling` (docs/model-decisions.md "Mass scaling and stiffness softening"): (s_m, s_k) as the scene gives them,
    # already applied to the materials, gravity and bonds above; None for a scene without the key (the trace then
    # has no `scaling`)
    scaling: tuple[float, float] | None = None
    # applied loads (docs/model-decisions.md "Bodies": `load: [F_x, F_y]` on a disc of a `list` group, PFC's
    # force-app): (N, 2) N, a constant force on each free disc (rows of 0 for the discs without one; driven discs never
    # carry one). None for a scene in which no disc gives `load`.
    load: np.ndarray | None = None
    # staged runs (docs/model-decisions.md "Staged runs"; reference/stages.py): the stages as the file gives them
    # (defaults filled), the walls' names (None for a wall without one) and the bond specs a stage makes; empty
    # without stages
    stages: tuple = ()
    wall_names: tuple = ()
    bond_specs: tuple = ()
    # clumps (docs/model-decisions.md "Clumps"): None for a scene without clump groups (the trace then has no
    # `clump`). A member's mass, inertia and their inverses above are its clump's (what its contacts use).
    clumps: Clumps | None = None

    @property
    def has_burgers(self) -> bool:
        return self.materials.burgers is not None

    @property
    def has_bonds(self) -> bool:
        return self.bonds is not None

    @property
    def has_measure(self) -> bool:
        return len(self.measure_names) > 0

    @property
    def has_servo(self) -> bool:
        return self.wall_servo is not None and bool(self.wall_servo.any())

    @property
    def particle_count(self) -> int:
        return int(self.radius.shape[0])

    @property
    def wall_count(self) -> int:
        return int(self.wall_material.shape[0])

    @property
    def free(self) -> np.ndarray:
        """The free discs: neither driven nor a clump's member (a member moves with its clump, docs "Clumps")."""
        if self.clumps is None:
            return ~self.driven
        return ~self.driven & ~self.clumps.member


@dataclass(frozen=True)
class ContactHistory:
    """Stored elastic shear force (and rolling moment, Burgers state) of the contacts of the last step, keyed by
    ordered pair.

    Disc-disc contacts by (i, j), i < j; disc-wall contacts by (disc, wall); both sorted lexicographically.
    With `tangential: "none"` the arrays stay empty (no history exists), unless the scene has Burgers contacts.
    """

    pair_i: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    pair_j: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    pair_shear: np.ndarray = field(default_factory=lambda: np.zeros(0))  # N, along t
    wall_i: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    wall_w: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    wall_shear: np.ndarray = field(default_factory=lambda: np.zeros(0))
    # stored rolling moment M_r (N m) of the same contacts, with `rolling: "linear"` (else empty)
    pair_rolling: np.ndarray = field(default_factory=lambda: np.zeros(0))
    wall_rolling: np.ndarray = field(default_factory=lambda: np.zeros(0))
    # Burgers contacts (docs/model-decisions.md "Burgers contacts"), in a scene with a Burgers material (else empty;
    # the keys above are then kept whatever `tangential` says): per contact (K, 4) F_n (N, compression positive),
    # u_kn (m), delta_prev (m), u_ks (m); the stored F_s is `pair_shear` / `wall_shear`. Rows of contacts that are
    # not Burgers contacts hold 0.
    pair_burgers: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    wall_burgers: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))


@dataclass(frozen=True)
class LedgerTotals:
    """The energy ledger's accumulators (J): work of the steps already done (0..n-1 at the start of step n)."""

    dashpot: float = 0.0
    slip: float = 0.0
    local_damping: float = 0.0
    boundary_work: float = 0.0
    removed: float = 0.0  # E_k + E_g the removed discs took out of the run
    bond_break: float = 0.0  # strain energy released by the bonds broken so far (docs/model-decisions.md "Bonds")
    initial_energy: float | None = None  # E_k + E_g + E_s of the step-0 ledger, once taken


@dataclass(frozen=True)
class State:
    step: int  # index n of the next step
    time: float  # t, s
    dt: float  # the step the next step uses, s
    dt_critical: float  # the latest estimate, s
    position: np.ndarray  # (N, 2) at t
    angle: np.ndarray  # (N,) at t
    velocity: np.ndarray  # (N, 2) at t - dt/2
    spin: np.ndarray  # (N,) at t - dt/2
    wall_from: np.ndarray  # (W, 2) at t
    wall_to: np.ndarray  # (W, 2) at t
    wall_pivot: np.ndarray  # (W, 2) at t
    history: ContactHistory
    ledger: LedgerTotals
    removed: np.ndarray | None = None  # (N,) bool: taken out of the run (guards.outside "remove"); None: none
    removals: tuple[tuple[int, int, float], ...] = ()  # (disc, step, time) in order of removal
    # the velocity of every wall for the next step's contact forces (W, 2): a servo wall's is the one it was given
    # at the end of the last step's stage 2 (its scene `velocity` at step 0); the others' is their scene velocity.
    # None when the scene has no servo wall (then scene.wall_velocity is used).
    wall_velocity: np.ndarray | None = None
    # bonds: their stored forces and intact flags (None without bonds), and the breaks so far, in order of breaking:
    # (bond, i, j, step, time, mode "tension" | "shear", x_c, y_c)
    bonds: BondState | None = None
    bond_breaks: tuple[tuple[int, int, int, int, float, str, float, float], ...] = ()
    # periodic scenes: the image counters (N, 2) int64 n_x, n_y of each disc (unwrapped position x + n_x L); None
    # without `periodic`. The position beside them is wrapped at the start of each step (stage 0), not before.
    images: np.ndarray | None = None
    # clumps: the bodies' state (None without clumps); the members' rows above are set from it
    clumps: ClumpState | None = None
