"""mulberry32, the seeded generator of random placement (docs/model-decisions.md, "Random placement").

The state is one unsigned 32-bit integer; `mulberry32_next(state) -> (state, u)` with u in [0, 1). Written on
Python integers masked to 32 bits, so every operation is exact (imul32 is the low 32 bits of the product).
"""
from __future__ import annotations

MASK32 = 0xFFFFFFFF
TWO_POW_32 = 4294967296.0


def imul32(a: int, b: int) -> int:
    """Low 32 bits of a*b, as an unsigned integer (JavaScript's Math.imul, read unsigned)."""
    return (a * b) & MASK32


def mulberry32_next(state: int) -> tuple[int, float]:
    """One draw: returns the new state and u in [0, 1)."""
    a = (state + 0x6D2B79F5) & MASK32
    t = imul32(a ^ (a >> 15), a | 1)
    t = ((t + imul32(t ^ (t >> 7), t | 61)) & MASK32) ^ t
    u = ((t ^ (t >> 14)) & MASK32) / TWO_POW_32
    return a, u


def mulberry32_sequence(seed: int, count: int) -> list[float]:
    """The first `count` draws of a generator seeded with `seed` (uint32)."""
    state = seed & MASK32
    out = []
    for _ in range(count):
        state, u = mulberry32_next(state)
        out.append(u)
    return out
