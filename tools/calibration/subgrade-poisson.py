#!/usr/bin/env python3
"""How much the subgrade's Poisson's ratio matters to the pavement's layered elastic answer (issue 15, the
calibration's subgrade; docs/calibration.md "The subgrade"): the box of public/scenes/pavement.json (rigid floor,
side rollers; reference/elastic/layered.py) with table 3's asphalt and base, and the subgrade at table 3's E' = 192.5
MPa with nu' from 0 (the road's square lattice) to 0.887 (table 3), and at E' = 150 MPa, nu' = 0 (the preset's, as
measured). Prints sigma_zz and sigma_xx at the circles' depths under tyre A and between the tyres, at planes bb and
cc under tyre A, and the surface deflection under tyre A, each against table 3's subgrade; and with the
subgrade at nu' = 0 and E' = table 3's constrained modulus E'/(1 - nu'^2) (a square lattice matched to it). About 10 s.

    .venv/bin/python tools/calibration/subgrade-poisson.py
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from reference.elastic.layered import Base, Layer, Strip, box_solution, layer_from_plane_strain  # noqa: E402

spec = __import__("importlib").import_module("pavement-reference")
TABLE_3 = {"asphalt": (2200e6, 0.35), "base": (800e6, 0.45)}


def main() -> None:
    scene = json.loads((ROOT / "public" / "scenes" / "pavement.json").read_text())
    g = spec.scene_geometry(scene)
    width = g["right"] - g["left"]
    bb, cc = g["interfaces"]["base/asphalt"], g["interfaces"]["subgrade/base"]
    thick = {"asphalt": g["surface"] - bb, "base": bb - cc, "subgrade": cc - g["floor"]}
    strips = [Strip(s["from"] - g["left"], s["to"] - g["left"], s["pressure"]) for s in g["strips"]]
    tyre = (g["strips"][0]["from"] + g["strips"][0]["to"]) / 2 - g["left"]
    centre = width / 2
    depths = {"bb": g["surface"] - bb, "cc (above)": g["surface"] - cc - 1e-4, "0.44 m": 0.44, "0.20 m": 0.20}
    print(f"subgrade {thick['subgrade']:.4f} m thick, base {thick['base']:.4f} m, asphalt {thick['asphalt']:.4f} m; tyre A at x = {tyre:.3f} m")

    def answer(e2d: float, nu2d: float) -> dict:
        layers = [Layer(thick["asphalt"], *TABLE_3["asphalt"]), Layer(thick["base"], *TABLE_3["base"]),
                  layer_from_plane_strain(thick["subgrade"], e2d, nu2d)]
        out = {}
        for name, z in depths.items():
            for where, x in (("A", tyre), ("mid", centre)):
                f = box_solution(layers, Base("rigid"), strips, width, [x], [z])
                out[f"{name} {where} s_zz"] = f.sigma_zz[0]
                out[f"{name} {where} s_xx"] = f.sigma_xx[0]
        f = box_solution(layers, Base("rigid"), strips, width, [tyre], [0.005])
        out["deflection A (mm)"] = f.u_z[0] * 1e3
        return out

    ref = answer(192.5e6, 0.887)
    # the constrained (oedometric) modulus of table 3's subgrade in plane strain, M = E'/(1 - nu'^2): what a thin
    # layer on a rigid floor shows under a vertical load; a square lattice (nu' = 0) of E' = M has the same
    constrained = 192.5e6 / (1 - 0.887 ** 2)
    print(f"table 3's subgrade: constrained modulus M = E'/(1 - nu'^2) = {constrained / 1e6:.0f} MPa")
    cases = [(192.5e6, 0.0), (192.5e6, 0.5), (192.5e6, 0.8), (150e6, 0.0), (constrained, 0.0)]
    print(f"{'quantity':<24}{'table 3 (192.5, 0.887)':>24}" + "".join(f"{f'{e/1e6:.1f}, {n:.3f}':>22}" for e, n in cases))
    results = [answer(e, n) for e, n in cases]
    for key, v in ref.items():
        unit = 1 if "mm" in key else 1e-3
        row = f"{key:<24}{v * unit:>24.4g}"
        for r in results:
            row += f"{r[key] * unit:>12.4g} ({100 * (r[key] / v - 1):+5.1f} %)"
        print(row)


if __name__ == "__main__":
    main()
