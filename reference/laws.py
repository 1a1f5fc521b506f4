"""Contact-law kernels: pure functions over arrays of contacts (one entry per contact), float64.

One section per law, in the order and with the names of the engine's `src/laws/` files (snake_case):
normal-linear, hertz-mindlin, burgers, tangential-coulomb, damping-viscous, rolling-linear, cohesion-constant,
bond-contact, bond-parallel, local-damping, normal-force (the no-pull clip the normal laws share). Each section's
main kernel has the law's name (`normal_linear`, `hertz_mindlin`, `burgers`, ...); its helpers follow it. The
equations are those of physics.md and docs/model-decisions.md, cited per kernel.

Argument order, the same in every kernel: first the history the law carries from the last step (stored F_s, M_r,
the Burgers state, a bond's forces), then this step's kinematics (overlap, relative velocities, spin increment, dt),
then the parameters (stiffnesses, dashpot coefficients, friction, caps, strengths). A law without history starts at
the kinematics. So `burgers_force(force, kelvin, du, ...)`, `tangential_coulomb(shear_old, delta, vs, dt, ...)`,
`rolling_linear(moment_old, dtheta, ...)`.

Sign conventions (physics.md): compression positive; n points from body i to body j; t = (-n_y, n_x);
v_n = v_rel . n (> 0 opening), v_s = v_rel . t, v_rel = (velocity of j) - (velocity of i) at the contact point.
The force on j is F_n n + F_s t, the force on i its opposite.
"""
from __future__ import annotations

import numpy as np


# ---- shared by the laws: bodies and how two bodies' values combine

def series_stiffness(k_i, k_j):
    """K = k_i k_j / (k_i + k_j): two per-body stiffnesses (N/m, > 0) in series (physics.md, seed eq. 4-7)."""
    return k_i * k_j / (k_i + k_j)


def mean(a, b):
    """(a + b) / 2: how Hertz-Mindlin combines the two bodies' G and nu."""
    return (a + b) / 2.0


def effective_mass(inv_mass_i, inv_mass_j):
    """m = 1 / (1/m_i + 1/m_j), with 1/m = 0 for a wall or a driven disc (docs/model-decisions.md)."""
    return 1.0 / (inv_mass_i + inv_mass_j)


def mass_and_inertia(mass_model: str, density, radius, thickness: float):
    """Mass and moment of inertia (physics.md "Bodies"): `disc` m = rho pi R^2 t, I = m R^2/2; `sphere`
    m = 4/3 pi rho R^3, I = 2/5 m R^2."""
    if mass_model == "disc":
        mass = density * np.pi * radius ** 2 * thickness
        inertia = mass * radius ** 2 / 2.0
    else:
        mass = 4.0 / 3.0 * np.pi * density * radius ** 3
        inertia = 2.0 / 5.0 * mass * radius ** 2
    return mass, inertia


# ---- normal-linear (physics.md "Contact laws", seed eq. 17)

def normal_linear(delta, vn, kn, cn, no_pull=True):
    """F_n = K_n delta - c_n v_n, clipped at 0 when `no_pull` (unbonded contacts do not pull; seed eq. 17).

    delta: overlap m (>= 0 in contact); vn: m/s, > 0 opening; kn: N/m; cn: N s/m. Returns F_n in N.
    `no_pull=False` exists only for tests that measure the unclipped spring-dashpot.
    """
    return normal_force(kn * delta, vn, cn, no_pull)


# ---- hertz-mindlin (physics.md eq. 12-15; docs/model-decisions.md "Hertz-Mindlin"): the 3D sphere formulas
# that PFC2D uses, applied to discs. G in Pa, nu in [0, 0.5), radii and overlaps in m.

def hertz_mindlin(delta, shear_modulus, poisson, radius_eff, coulomb: bool = True):
    """(F_el, K_t, K_s) of a Hertz-Mindlin contact at overlap delta >= 0: F_el = A delta^(3/2) (N), the tangent
    stiffness K_t = 3/2 A sqrt(delta) (N/m) and Mindlin's K_s at this F_el (N/m; 0 when `coulomb` is False, with
    tangential "none"). G, nu the means of the two bodies', R* from `hertz_effective_radius` or
    `hertz_wall_radius`."""
    elastic, tangent = hertz_normal(hertz_coefficient(shear_modulus, poisson, radius_eff), delta)
    if coulomb:
        shear = mindlin_shear_stiffness(shear_modulus, poisson, radius_eff, elastic)
    else:
        shear = np.zeros_like(tangent)
    return elastic, tangent, shear


def hertz_effective_radius(r_i, r_j):
    """R* = 2 R_i R_j / (R_i + R_j) of two discs (m); against a wall use `hertz_wall_radius`."""
    return 2.0 * r_i * r_j / (r_i + r_j)


def hertz_wall_radius(r_i):
    """R* = 2 R_i of a disc against a wall (the limit R_j -> infinity of the pair formula)."""
    return 2.0 * r_i


def hertz_coefficient(shear_modulus, poisson, radius_eff):
    """A = 2 G sqrt(2 R*) / (3 (1 - nu)) (N/m^(3/2)), so that F_el = A delta^(3/2); G, nu the contact's means."""
    return 2.0 * shear_modulus * np.sqrt(2.0 * radius_eff) / (3.0 * (1.0 - poisson))


def hertz_normal(coefficient, delta):
    """Hertz normal law at overlap delta >= 0: (F_el, K_t).

    secant k_n = A sqrt(delta); elastic force F_el = k_n delta = A delta^(3/2) (N);
    tangent stiffness K_t = dF_el/d(delta) = 3/2 k_n (N/m), the one of small oscillations (dashpot, dt_crit).
    """
    secant = coefficient * np.sqrt(delta)
    return secant * delta, 1.5 * secant


def mindlin_shear_stiffness(shear_modulus, poisson, radius_eff, elastic):
    """K_s = 2 (3 G^2 (1 - nu) R*)^(1/3) / (2 - nu) * F_el^(1/3) (N/m); 0 when F_el = 0."""
    return (2.0 * np.cbrt(3.0 * shear_modulus * shear_modulus * (1.0 - poisson) * radius_eff) / (2.0 - poisson)
            * np.cbrt(elastic))


# ---- burgers (docs/model-decisions.md "Burgers contacts"; physics.md "Burgers", seed eq. 66): per direction a
# Maxwell element (spring K_m, dashpot C_m) in series with a Kelvin element (spring K_k, dashpot C_k), the dashpots
# integrated by the trapezoid rule (as PFC's Burger's model). Forces in N, displacements in m, h = dt in s.

def burgers(rows_old, shear_old, delta, vs, dt, params, friction):
    """One step of Burgers contacts, from their history rows_old (K, 4): F_n, u_kn, delta_prev, u_ks, and stored
    F_s (None without coulomb); this step's overlap delta and v_s at t - dt/2; their parameters (K, 8): normal
    K_m, C_m, K_k, C_k, then shear K_m, C_m, K_k, C_k, and friction mu.

    Normal: du = delta - delta_prev, F' from F_n, u_kn; F_n = max(F', 0) (no pull), u_kn' with that F_n,
    delta_prev = delta. Shear (coulomb), for G = -F_s: du = v_s dt, G' from G, u_ks; F_s = -G' capped at mu F_n
    (the new F_n; sliding when capped), u_ks' with the capped G' = -F_s. Energies F^2/(2 K_m) + K_k u_k^2/2 per
    direction; dissipation per direction (F_old + F_new)/2 du - (E_new - E_old).

    Returns (F_n, F_s, sliding, trial F_s = -G' before the cap, new rows (K, 4), strain (K,), dissipation (K,))."""
    fn_old, ukn_old, delta_old, uks_old = rows_old[:, 0], rows_old[:, 1], rows_old[:, 2], rows_old[:, 3]
    km, cm, kk, ck = params[:, 0], params[:, 1], params[:, 2], params[:, 3]
    a, b, cc, dd = burgers_coefficients(km, cm, kk, ck, dt)
    du = delta - delta_old
    fn = np.maximum(burgers_force(fn_old, ukn_old, du, a, b, cc, dd), 0.0)
    ukn = burgers_kelvin(ukn_old, fn_old, fn, a, b, ck, dt)
    energy_old = burgers_energy(fn_old, ukn_old, km, kk)
    strain = burgers_energy(fn, ukn, km, kk)
    dashpot = (fn_old + fn) / 2.0 * du - (strain - energy_old)
    count = delta.size
    shear, sliding, trial, uks = np.zeros(count), np.zeros(count, dtype=bool), np.zeros(count), np.zeros(count)
    if shear_old is not None:
        km, cm, kk, ck = params[:, 4], params[:, 5], params[:, 6], params[:, 7]
        a, b, cc, dd = burgers_coefficients(km, cm, kk, ck, dt)
        g_old = -shear_old
        du = vs * dt
        trial = -burgers_force(g_old, uks_old, du, a, b, cc, dd)
        cap = friction * fn
        sliding = np.abs(trial) > cap
        shear = np.where(sliding, np.sign(trial) * cap, trial)
        g_new = -shear
        uks = burgers_kelvin(uks_old, g_old, g_new, a, b, ck, dt)
        energy_old = burgers_energy(g_old, uks_old, km, kk)
        energy_new = burgers_energy(g_new, uks, km, kk)
        strain = strain + energy_new
        dashpot = dashpot + ((g_old + g_new) / 2.0 * du - (energy_new - energy_old))
    rows = np.stack([fn, ukn, delta, uks], axis=1)
    return fn, shear, sliding, trial, rows, strain, dashpot


def burgers_coefficients(km, cm, kk, ck, h):
    """(A, B, Cc, Dd): A = 1 + K_k h/(2 C_k), B = 1 - K_k h/(2 C_k), Cc = h/(2 C_k A) + 1/K_m + h/(2 C_m),
    Dd = 1/K_m - h/(2 C_k A) - h/(2 C_m)."""
    a = 1.0 + kk * h / (2.0 * ck)
    b = 1.0 - kk * h / (2.0 * ck)
    cc = h / (2.0 * ck * a) + 1.0 / km + h / (2.0 * cm)
    dd = 1.0 / km - h / (2.0 * ck * a) - h / (2.0 * cm)
    return a, b, cc, dd


def burgers_force(force, kelvin, du, a, b, cc, dd):
    """F' = (du + (1 - B/A) u_k + Dd F) / Cc: the element's force after a displacement increment du, from its force
    F and Kelvin displacement u_k of the last step."""
    return (du + (1.0 - b / a) * kelvin + dd * force) / cc


def burgers_kelvin(kelvin, force_old, force_new, a, b, ck, h):
    """u_k' = (B u_k + h/(2 C_k) (F' + F)) / A, from u_k and F of the last step, with F' the force as finally kept
    (clipped or capped)."""
    return (b * kelvin + h / (2.0 * ck) * (force_new + force_old)) / a


def burgers_energy(force, kelvin, km, kk):
    """The energy stored in the element's two springs: F^2/(2 K_m) + K_k u_k^2/2 (J)."""
    return force * force / (2.0 * km) + kk * kelvin * kelvin / 2.0


def burgers_creep(force, t, km, cm, kk, ck):
    """Closed-form creep under a constant force F applied at t = 0 (the inverse of seed eq. 66):
    u(t) = F (1/K_m + t/C_m + (1 - exp(-t K_k/C_k))/K_k)."""
    return force * (1.0 / km + t / cm + (1.0 - np.exp(-t * kk / ck)) / kk)


# ---- tangential-coulomb (physics.md "Contact laws"; seed eq. 8-10, 18)

def tangential_coulomb(shear_old, delta, vs, dt, ks, cs, mu, kn):
    """Incremental elastic shear force capped by Coulomb friction.

    trial F_s* = F_s_old - K_s v_s dt; cap C = mu K_n delta (the elastic normal force, as PFC's linear model);
    |F_s*| > C: F_s = sign(F_s*) C, sliding; else F_s = F_s*, sticking.
    The stored (elastic) part is F_s; the applied shear is F_s - c_s v_s while sticking, F_s while sliding
    (the dashpot is off while sliding, so friction never exceeds the cap).

    Returns (stored F_s, applied shear, sliding mask, trial F_s*), all per contact, N.
    """
    return tangential_coulomb_capped(shear_old, vs, dt, ks, cs, mu * kn * delta)


def tangential_coulomb_capped(shear_old, vs, dt, ks, cs, cap):
    """`tangential_coulomb` with the Coulomb cap C (N) given: mu K_n delta (linear) or mu F_el (Hertz-Mindlin)."""
    trial = shear_old - ks * vs * dt
    sliding = np.abs(trial) > cap
    stored = np.where(sliding, np.sign(trial) * cap, trial)
    applied = np.where(sliding, stored, stored - cs * vs)
    return stored, applied, sliding, trial


def tangential_none(count):
    """No shear force and no history: `tangential: "none"`. Same outputs as `tangential_coulomb`."""
    zeros = np.zeros(count)
    return zeros, zeros.copy(), np.zeros(count, dtype=bool), zeros.copy()


# ---- damping-viscous (physics.md "Viscous damping", seed eq. 19-24)

def damping_viscous(restitution, kn, ks, mass):
    """(c_n, c_s) = 2 beta sqrt(K m) of each contact, beta from its restitution e (`damping_ratio_from_restitution`),
    K its K_n (or the Hertz tangent K_t) and K_s, m its effective mass (kg). N s/m."""
    beta = damping_ratio_from_restitution(restitution)
    return dashpot_coefficient(beta, kn, mass), dashpot_coefficient(beta, ks, mass)


def damping_ratio_from_restitution(restitution):
    """beta = -ln e / sqrt(ln^2 e + pi^2), e in (0, 1]; beta = 0 for e = 1 (seed eq. 24 with its sign fixed).

    It is the inverse of e = exp(-beta pi / sqrt(1 - beta^2)), the restitution of a linear spring-dashpot that
    is allowed to pull (the contact ends when the overlap returns to zero).
    """
    log_e = np.log(np.asarray(restitution, dtype=np.float64))
    beta = -log_e / np.sqrt(log_e * log_e + np.pi * np.pi)
    return beta + 0.0  # turns -0.0 (e = 1) into +0.0


def dashpot_coefficient(beta, stiffness, mass):
    """c = 2 beta sqrt(K m) (N s/m), the viscous dashpot of a contact (physics.md, seed eq. 19-23)."""
    return 2.0 * beta * np.sqrt(stiffness * mass)


# ---- rolling-linear (`contactModel.rolling: "linear"`, PFC's rrlinear; docs/model-decisions.md "Rolling
# resistance"). A moment M_r (N m) per contact: it acts +M_r on body j and -M_r on body i.

def rolling_linear(moment_old, dtheta, kr, cap):
    """Incremental rolling moment with a cap, no dashpot.

    trial M* = M_old - k_r dtheta, dtheta = (w_j - w_i) dt; cap = mu_r Rbar F_el (F_el the elastic normal force);
    |M*| > cap: M = sign(M*) cap (rolling slip), else M = M*.
    Returns (stored M, slipping mask, trial M*), per contact, N m.
    """
    trial = moment_old - kr * dtheta
    slipping = np.abs(trial) > cap
    moment = np.where(slipping, np.sign(trial) * cap, trial)
    return moment, slipping, trial


def rolling_radius(r_i, r_j):
    """Rbar = R_i R_j / (R_i + R_j) of two discs (m); against a wall use `rolling_wall_radius`."""
    return r_i * r_j / (r_i + r_j)


def rolling_wall_radius(r_i):
    """Rbar = R_i of a disc against a wall (the limit R_j -> infinity of the pair formula)."""
    return r_i + 0.0


def rolling_stiffness(ks, rbar):
    """k_r = K_s Rbar^2 (N m / rad), K_s the contact's shear stiffness this step (series value or Mindlin's)."""
    return ks * rbar * rbar


# ---- cohesion-constant (`contactModel.cohesion: "constant"`; docs/model-decisions.md "Cohesion")

def cohesion_constant(spring_dashpot, cohesion):
    """F_n = (the clipped spring-dashpot force) - F_c (N, compression positive): the pull F_c acts after the
    no-pull clip while the contact overlaps."""
    return spring_dashpot - cohesion


def cohesion_energy(cohesion, overlap) -> float:
    """sum over contacts of U = -F_c delta (J): the pull's potential, part of the strain energy."""
    return float(-np.sum(cohesion * overlap))


# ---- bond-contact (physics.md "Contact bond"; docs/model-decisions.md "Bonds")

def bond_contact(shear_old, stretch, vn, vs, dt, kn, ks, cn, cs, coulomb: bool):
    """An intact contact bond: F_el = K_n (delta - delta_0), F_n = F_el - c_n v_n (no clip: it may pull),
    F_s = F_s_old - K_s v_s dt (stored, no Coulomb cap), applied shear F_s - c_s v_s (both 0 without coulomb);
    strain K_n (delta - delta_0)^2/2 + F_s^2/(2 K_s); dashpot work ((F_el - F_n) v_n + (F_s - F_sa) v_s) dt.

    stretch = delta - delta_0 (m). Returns (F_el, F_n, F_s, applied F_s, strain, dashpot), per bond."""
    count = np.shape(stretch)[0]
    elastic = kn * stretch
    fn = elastic - cn * vn  # no clip: a contact bond may pull
    if coulomb:
        fs = shear_old - ks * vs * dt  # stored; no Coulomb cap
        fs_applied = fs - cs * vs
    else:
        fs = np.zeros(count)
        fs_applied = np.zeros(count)
    with np.errstate(divide="ignore", invalid="ignore"):
        strain = kn * stretch * stretch / 2.0
        if coulomb:
            strain = strain + fs * fs / (2.0 * ks)
    dashpot = ((elastic - fn) * vn + (fs - fs_applied) * vs) * dt
    return elastic, fn, fs, fs_applied, strain, dashpot


def bond_contact_breaks(elastic, shear, normal_strength, shear_strength):
    """(tension, shear) masks of the strength test: tension when -F_el >= F_nc, shear when |F_s| >= F_sc."""
    return -elastic >= normal_strength, np.abs(shear) >= shear_strength


# ---- bond-parallel (physics.md "Parallel bond"; Potyondy & Cundall 2004)

def bond_parallel(normal_old, shear_old, moment_old, vn, vs, dw, dt, kbn, kbs, area, inertia, rb):
    """An intact parallel bond: Fb_n += kb_n A (-v_n dt), Fb_s -= kb_s A (v_s dt), Mb -= kb_n Ib dw dt with
    dw = w_j - w_i; strain Fb_n^2/(2 kb_n A) + Fb_s^2/(2 kb_s A) + Mb^2/(2 kb_n Ib); its stresses
    sigma = -Fb_n/A + |Mb| Rb/Ib (tension positive) and tau = |Fb_s|/A.

    kb_n, kb_s in Pa/m, A = 2 Rb t (m^2), Ib = 2/3 Rb^3 t (m^4), Rb (m).
    Returns (Fb_n, Fb_s, Mb, strain, sigma, tau), per bond."""
    fbn = normal_old + kbn * area * (-vn * dt)
    fbs = shear_old - kbs * area * (vs * dt)
    mb = moment_old - kbn * inertia * dw * dt
    with np.errstate(divide="ignore", invalid="ignore"):
        strain = fbn * fbn / (2.0 * kbn * area) + fbs * fbs / (2.0 * kbs * area) + mb * mb / (2.0 * kbn * inertia)
        sigma = -fbn / area + np.abs(mb) * rb / inertia
        tau = np.abs(fbs) / area
    return fbn, fbs, mb, strain, sigma, tau


def bond_parallel_breaks(sigma, tau, normal_strength, shear_strength):
    """(tension, shear) masks of the strength test: tension when sigma >= sigma_c, shear when tau >= tau_c."""
    return sigma >= normal_strength, tau >= shear_strength


# ---- local-damping (physics.md "Damping of the motion", seed eq. 54-59)

def local_damping(velocity, spin, force, moment, alpha):
    """F_d = -alpha sign(v) |F| per component and M_d = -alpha sign(w) |M|: v (N, 2), w at t - dt/2; F (N, 2) the
    force sum with the body force (F_contact + m g), M the moment sum; alpha in [0, 1). sign(0) = 0."""
    return -alpha * np.sign(velocity) * np.abs(force), -alpha * np.sign(spin) * np.abs(moment)


# ---- normal-force: the no-pull clip every normal law shares

def normal_force(elastic, vn, cn, no_pull=True):
    """F_n = F_el - c_n v_n, clipped at 0 when `no_pull` (unbonded contacts do not pull; seed eq. 17).

    elastic: the elastic normal force F_el, N (K_n delta for the linear law, A delta^(3/2) for Hertz);
    vn: m/s, > 0 opening; cn: N s/m. `no_pull=False` exists only for tests that measure the unclipped law.
    """
    fn = elastic - cn * vn
    if no_pull:
        fn = np.maximum(fn, 0.0)
    return fn
