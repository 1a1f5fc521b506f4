"""mulberry32 (docs/model-decisions.md, "Random placement") against known outputs.

Source of the expected values: the canonical JavaScript mulberry32 (bryc, github.com/bryc/code, file
jshash/PRNGs.md: `t = a += 0x6D2B79F5; t = Math.imul(t ^ t >>> 15, t | 1); t ^= t + Math.imul(t ^ t >>> 7, t | 61);
return ((t ^ t >>> 14) >>> 0) / 4294967296;`) run under Node 20; printed with JSON.stringify (round-trip exact).
"""
from reference.rng import mulberry32_next, mulberry32_sequence

KNOWN = {
    1: [0.6270739405881613, 0.002735721180215478, 0.5274470399599522, 0.9810509674716741, 0.9683778982143849],
    7: [0.011704753153026104, 0.06195825757458806, 0.97690763277933, 0.6990287057124078, 0.5214452685322613],
    0: [0.26642920868471265, 0.0003297457005828619, 0.2232720274478197, 0.1462021479383111, 0.46732782293111086],
    4294967295: [0.8964226141106337, 0.189478256739676, 0.7156526781618595, 0.9440599093213677,
                 0.8452364315744489],
}


def _independent_mulberry32(seed, count):
    """A second formulation: signed 32-bit arithmetic as JavaScript does it (ToInt32 after every operation)."""
    def int32(v):
        v &= 0xFFFFFFFF
        return v - (1 << 32) if v >= (1 << 31) else v

    def urshift(v, s):
        return (v & 0xFFFFFFFF) >> s

    def imul(a, b):
        return int32(int32(a) * int32(b))

    a = seed
    out = []
    for _ in range(count):
        a = int32(a + 0x6D2B79F5)
        t = imul(a ^ urshift(a, 15), a | 1)
        t = int32(t ^ int32(t + imul(t ^ urshift(t, 7), t | 61)))
        out.append(urshift(t ^ urshift(t, 14), 0) / 4294967296)
    return out


def test_known_outputs():
    for seed, expected in KNOWN.items():
        assert mulberry32_sequence(seed, 5) == expected  # exact: the generator is integer arithmetic


def test_independent_formulation_agrees():
    for seed in (1, 2, 7, 12345, 2 ** 31, 2 ** 32 - 1):
        assert mulberry32_sequence(seed, 200) == _independent_mulberry32(seed, 200)


def test_state_is_passed_explicitly():
    state, u = mulberry32_next(1)
    assert u == KNOWN[1][0] and state == (1 + 0x6D2B79F5)
    _, u2 = mulberry32_next(state)
    assert u2 == KNOWN[1][1]
