"""Contact-law kernels against hand-computed values (physics.md, "Contact laws"; docs/model-decisions.md)."""
import math

import numpy as np

from reference.laws import (damping_ratio_from_restitution, dashpot_coefficient, effective_mass, normal_linear,
                            series_stiffness, tangential_coulomb)


def test_series_stiffness():
    # 1e6 and 1e6 in series: 1e12 / 2e6 = 5e5; 1e6 and 3e6: 3e12 / 4e6 = 7.5e5 (exact in float64)
    assert series_stiffness(1e6, 1e6) == 5e5
    assert series_stiffness(1e6, 3e6) == 7.5e5


def test_effective_mass_with_wall():
    # 1/(1/2 + 1/2) = 1 for two discs of 2 kg; against a wall (1/m = 0) it is the disc's mass (exact here)
    assert effective_mass(0.5, 0.5) == 1.0
    assert effective_mass(0.25, 0.0) == 4.0


def test_beta_from_restitution():
    # e = 1: beta = 0; e = 0.5: beta = ln 2 / sqrt(ln^2 2 + pi^2) = 0.2154537619662468 (hand: 0.693147/3.217009);
    # the sign is the corrected one of seed eq. 24 (beta > 0 for e < 1). Tolerance: a few ulps of the formula.
    assert damping_ratio_from_restitution(1.0) == 0.0
    assert math.copysign(1.0, damping_ratio_from_restitution(1.0)) == 1.0
    beta = float(damping_ratio_from_restitution(0.5))
    assert abs(beta - 0.2154537619662468) < 1e-15
    # inverse relation e = exp(-beta pi / sqrt(1 - beta^2)) (underdamped oscillator); round-off tolerance
    assert abs(math.exp(-beta * math.pi / math.sqrt(1 - beta ** 2)) - 0.5) < 1e-14


def test_dashpot_coefficient():
    # c = 2 beta sqrt(K m): 2 * 0.5 * sqrt(4e6 * 1) = 2000 (exact)
    assert dashpot_coefficient(0.5, 4e6, 1.0) == 2000.0


def test_normal_linear_and_no_pull():
    # F_n = K_n delta - c_n v_n: 1e6 * 1e-4 - 10 * 2 = 80 N (closing or opening handled by the sign of v_n)
    assert normal_linear(np.array([1e-4]), np.array([2.0]), np.array([1e6]), np.array([10.0]))[0] == 80.0
    # an opening contact whose dashpot exceeds the spring would pull: clipped to 0 (unbonded, no pull) ...
    assert normal_linear(np.array([1e-4]), np.array([2.0]), np.array([1e6]), np.array([100.0]))[0] == 0.0
    # ... unless the test-only switch lets it pull: 100 - 200 = -100 N
    assert normal_linear(np.array([1e-4]), np.array([2.0]), np.array([1e6]), np.array([100.0]),
                         no_pull=False)[0] == -100.0


def test_coulomb_sign_convention_and_cap():
    # physics.md: F_s = F_s_old - K_s v_s dt; v_s = v_rel . t > 0 (j moves along +t relative to i) gives a
    # negative F_s, i.e. a force on j along -t: friction opposes the relative motion.
    ks, cs, mu, kn, delta, dt = (np.array([1e5]), np.array([0.0]), np.array([0.5]), np.array([1e6]),
                                 np.array([1e-4]), 1e-3)
    stored, applied, sliding, trial = tangential_coulomb(np.array([0.0]), delta, np.array([0.1]), dt,
                                                         ks, cs, mu, kn)
    # trial = -1e5 * 0.1 * 1e-3 = -10 N; cap = 0.5 * 1e6 * 1e-4 = 50 N: sticking
    assert trial[0] == -10.0 and stored[0] == -10.0 and not sliding[0] and applied[0] == -10.0
    # from F_s_old = -45: trial -55 exceeds the cap: F_s = sign(trial) * cap = -50, sliding
    stored, applied, sliding, trial = tangential_coulomb(np.array([-45.0]), delta, np.array([0.1]), dt,
                                                         ks, cs, mu, kn)
    assert trial[0] == -55.0 and stored[0] == -50.0 and sliding[0] and applied[0] == -50.0


def test_coulomb_dashpot_only_while_sticking():
    # sticking: applied = F_s - c_s v_s = -10 - 20 * 0.1 = -12; sliding: the dashpot is off (applied = F_s)
    ks, mu, kn, delta, dt = np.array([1e5]), np.array([0.5]), np.array([1e6]), np.array([1e-4]), 1e-3
    cs = np.array([20.0])
    _, applied, sliding, _ = tangential_coulomb(np.array([0.0]), delta, np.array([0.1]), dt, ks, cs, mu, kn)
    assert not sliding[0] and abs(applied[0] - (-12.0)) < 1e-12
    _, applied, sliding, _ = tangential_coulomb(np.array([-45.0]), delta, np.array([0.1]), dt, ks, cs, mu, kn)
    assert sliding[0] and applied[0] == -50.0
