#!/usr/bin/env python3
"""The layered elastic reference of the pavement scene (issue 15): reads public/scenes/pavement.json, solves its
box (reference/elastic/layered.py, the Fourier series for side rollers on a rigid floor) with the seed's table 3
moduli, and writes public/scenes/reference/pavement.layered.json: the fields at the measurement circles' centres and
their means over the circles, along depth lines under a tyre and between the tyres, and across planes aa (the
surface), bb (asphalt/base) and cc (base/subgrade).

    .venv/bin/python tools/pavement-reference.py [--scene FILE] [--out FILE] [--check] [--moduli JSON]

--check recomputes and exits 1 when the committed file differs (tests/reference/test_layered_elastic.py does the
same). About 2 s.

Geometry taken from the scene: the box from its walls (floor and side walls), the surface from its profiles, the
interfaces from its grains (per 5 cm column, midway between the lower layer's highest grain top and the upper
layer's lowest grain bottom; the median over the columns), the tyres from its loads (each cluster's total load and
load-weighted centre) with the seed's tyre width, 0.218 m (the scene's loads are per grain; the strip is the tyre).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from reference.elastic.layered import (Base, Layer, Strip, box_circle_mean, box_solution,  # noqa: E402
                                       plane_strain_constants)

SCENE = ROOT / "public" / "scenes" / "pavement.json"
OUT = ROOT / "public" / "scenes" / "reference" / "pavement.layered.json"
TYRE_WIDTH = 0.218  # m, the seed's twin tyre (Dondi et al. 2007): 8 bar on 0.218 m
# seed table 3 (Dondi et al. 2007): Young's modulus (Pa) and Poisson's ratio, top down; the half-space under them
# (E = 1e12 Pa, nu = 0.5) is the DEM's rigid floor here
TABLE_3 = {"asphalt": (2200e6, 0.35), "base": (800e6, 0.45), "subgrade": (150e6, 0.47)}
ORDER = ("asphalt", "base", "subgrade")
MODULI_SOURCE = ("seed table 3 (Dondi et al. 2007), the 3D constants E, nu of plane strain; planeStrain*: "
                 "E' = E/(1 - nu^2), nu' = nu/(1 - nu), what a 2D test measures")
SIGNIFICANT = 10  # digits written: the staleness check compares to 1e-8 relative


def scene_geometry(scene: dict) -> dict:
    """Box, interfaces, surface, strips and circles of the pavement scene (see the module doc)."""
    walls = scene["walls"]
    xs = [p[0] for w in walls for p in (w["from"], w["to"])]
    floor = min(p[1] for w in walls for p in (w["from"], w["to"]))
    left, right = min(xs), max(xs)
    surface = scene["profiles"][0]["surface"]
    group = scene["particles"][0]
    discs = group["discs"]
    material = np.array([d.get("material", group["material"]) for d in discs])
    x = np.array([d["x"] for d in discs])
    top = np.array([d["y"] + d["radius"] for d in discs])
    bottom = np.array([d["y"] - d["radius"] for d in discs])
    column = np.floor(x / 0.05)
    interfaces = {}
    for lower, upper in (("subgrade", "base"), ("base", "asphalt")):
        mids = []
        for c in np.unique(column):
            a, b = (column == c) & (material == lower), (column == c) & (material == upper)
            if a.any() and b.any():
                mids.append((top[a].max() + bottom[b].min()) / 2)
        interfaces[f"{lower}/{upper}"] = float(np.median(mids))
    loaded = [(d["x"], d["load"][1]) for d in discs if "load" in d]
    centre = (left + right) / 2
    strips = []
    for side in (-1, 1):
        cluster = [(xi, fy) for xi, fy in loaded if (xi - centre) * side > 0]
        force = -sum(fy for _, fy in cluster)  # N per metre of thickness (the scene's thickness: 1 m)
        mid = sum(xi * fy for xi, fy in cluster) / sum(fy for _, fy in cluster)
        strips.append({"from": mid - TYRE_WIDTH / 2, "to": mid + TYRE_WIDTH / 2, "pressure": force / TYRE_WIDTH})
    return {"left": left, "right": right, "floor": floor, "surface": surface, "interfaces": interfaces,
            "strips": strips, "circles": scene["measure"]}


def _round(values) -> list:
    return [float(f"{v:.{SIGNIFICANT}g}") if np.isfinite(v) else None for v in np.asarray(values, dtype=float).ravel()]


def _scene_frame(fields) -> dict:
    """The layered module's fields (z down) in the scene's frame (y up), compression positive like the DEM's
    measure: sigma_yy = sigma_zz, sigma_xy = -tau_xz, u_y = -u_z."""
    return {"sigma_xx": _round(fields.sigma_xx), "sigma_yy": _round(fields.sigma_zz),
            "sigma_xy": _round(-np.asarray(fields.tau_xz)), "u_x": _round(fields.u_x),
            "u_y": _round(-np.asarray(fields.u_z))}


def compute(scene: dict, scene_name: str = "pavement.json", moduli: dict | None = None,
            moduli_source: str = MODULI_SOURCE) -> dict:
    """The reference of the pavement scene; moduli: {layer: (E Pa, nu)} for asphalt, base, subgrade (default
    table 3; calibrated plane-strain E', nu' convert with layered.layer_from_plane_strain's formulas)."""
    moduli = TABLE_3 if moduli is None else moduli
    if set(moduli) != set(ORDER):
        raise ValueError(f"moduli: needs exactly {', '.join(ORDER)}, got {', '.join(sorted(moduli))}")
    g = scene_geometry(scene)
    width = g["right"] - g["left"]
    depth_of = lambda y: g["surface"] - y  # noqa: E731
    bb, cc = g["interfaces"]["base/asphalt"], g["interfaces"]["subgrade/base"]
    tops = {"asphalt": g["surface"], "base": bb, "subgrade": cc}
    bottoms = {"asphalt": bb, "base": cc, "subgrade": g["floor"]}
    layers = [Layer(tops[n] - bottoms[n], *moduli[n]) for n in ORDER]
    base = Base("rigid")
    strips = [Strip(s["from"] - g["left"], s["to"] - g["left"], s["pressure"]) for s in g["strips"]]
    solve = lambda x, y, side="below": box_solution(layers, base, strips, width, np.asarray(x) - g["left"],  # noqa
                                                    depth_of(np.asarray(y)), side=side)

    circles = []
    for c in g["circles"]:
        cx, cy = c["centre"]
        at_centre = solve([cx], [cy])
        mean = box_circle_mean(layers, base, strips, width, cx - g["left"], depth_of(cy), c["radius"])
        circles.append({"name": c["name"], "centre": c["centre"], "radius": c["radius"],
                        "atCentre": {k: v[0] for k, v in _scene_frame(at_centre).items()},
                        "mean": {k: v[0] for k, v in _scene_frame(mean).items()}})

    # depth lines: every 1 cm from 1 cm below the surface to the floor, each interface twice (above, then below)
    thickness = g["surface"] - g["floor"]
    depths = np.round(np.arange(0.01, thickness, 0.01), 10)
    lines = []
    tyre_x = (g["strips"][0]["from"] + g["strips"][0]["to"]) / 2
    centre_x = (g["left"] + g["right"]) / 2
    interface_depths = [g["surface"] - yi for yi in (bb, cc)]
    entries = sorted([(z, 1) for z in depths] + [(z, 0) for z in interface_depths] + [(z, 2) for z in interface_depths])
    z_line = np.array([z for z, _ in entries])
    sides = ["above" if tag == 0 else "below" for _, tag in entries]
    for name, x0 in (("under tyre A", tyre_x), ("between the tyres", centre_x)):
        columns = {f: np.zeros(z_line.size) for f in ("sigma_zz", "sigma_xx", "tau_xz", "u_x", "u_z")}
        for side in ("above", "below"):
            pick = np.array([s == side for s in sides])
            part = box_solution(layers, base, strips, width, np.full(pick.sum(), x0 - g["left"]), z_line[pick],
                                side=side)
            for f in columns:
                columns[f][pick] = getattr(part, f)
        fields = type(part)(**columns)
        lines.append({"name": name, "x": x0, "y": _round(g["surface"] - z_line), "side": sides,
                      **_scene_frame(fields)})

    # planes across the box: every 1 cm, 1 cm from each wall
    x = np.round(np.arange(g["left"] + 0.01, g["right"] - 0.005, 0.01), 10)
    planes = []
    surface_u = solve(x, np.full(x.size, g["surface"]))
    just_below = solve(x, np.full(x.size, g["surface"] - 0.01))
    aa = _scene_frame(just_below)
    aa.update({"u_x": _scene_frame(surface_u)["u_x"], "u_y": _scene_frame(surface_u)["u_y"]})
    planes.append({"name": "aa", "what": "the surface: u at y = surface (the deflection bowl); stresses 1 cm below "
                   "it (at the surface the stress series converge only in the mean)",
                   "y": g["surface"], "stressY": g["surface"] - 0.01, **aa})
    for name, yi, what in (("bb", bb, "asphalt/base"), ("cc", cc, "base/subgrade")):
        for side in ("above", "below"):
            planes.append({"name": name, "what": f"the {what} interface, in the layer {side} it", "y": yi,
                           "side": side, **_scene_frame(solve(x, np.full(x.size, yi), side))})

    return {
        "format": "dem2d-layered-reference", "version": 1, "scene": scene_name,
        "generator": "tools/pavement-reference.py (reference/elastic/layered.py)",
        "method": "plane strain, bonded isotropic elastic layers on a rigid floor in a box with side rollers "
                  "(u_x = 0, no shear at the walls): a Fourier cosine/sine series, each mode solved exactly by the "
                  "global-matrix (transfer-matrix) method of Small & Booker (1984) / Burmister (1945) in 2D; "
                  "circle means exact along x, Gauss-Legendre across",
        "units": {"length": "m", "stress": "Pa", "displacement": "m", "pressure": "Pa"},
        "frame": "the scene's: x across, y up; stresses compression positive like the DEM's measurement circles "
                 "(sigma_xy = -tau_xz of reference/elastic/layered.py, whose z points down); u_y up",
        "box": {"left": g["left"], "right": g["right"], "floor": g["floor"], "surface": g["surface"]},
        "layers": [{"name": n, "top": tops[n], "bottom": bottoms[n], "thickness": tops[n] - bottoms[n],
                    "modulus": moduli[n][0], "poisson": moduli[n][1],
                    "planeStrainModulus": plane_strain_constants(*moduli[n])[0],
                    "planeStrainPoisson": plane_strain_constants(*moduli[n])[1]} for n in ORDER],
        "moduliSource": moduli_source,
        "base": {"kind": "rigid", "note": "the seed's half-space (E = 1e12 Pa, nu = 0.5) is 7000 times stiffer "
                 "than the subgrade: its stresses differ from the rigid floor's by 2e-4 p"},
        "strips": g["strips"],
        "circles": circles, "lines": lines, "planes": planes,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", type=Path, default=SCENE)
    parser.add_argument("--out", type=Path, default=OUT)
    parser.add_argument("--check", action="store_true", help="exit 1 if the written file is stale")
    parser.add_argument("--moduli", type=str, default=None,
                        help='JSON {"asphalt": [E, nu], "base": ..., "subgrade": ...} (Pa, -; 3D constants) in place of '
                             'table 3, with --moduli-source saying where they come from')
    parser.add_argument("--moduli-source", type=str, default="given on the command line")
    args = parser.parse_args()
    moduli = None
    if args.moduli is not None:
        moduli = {k: (float(v[0]), float(v[1])) for k, v in json.loads(args.moduli).items()}
    data = compute(json.loads(args.scene.read_text()), args.scene.name,
                   **({} if moduli is None else {"moduli": moduli, "moduli_source": args.moduli_source}))
    text = json.dumps(data, indent=1) + "\n"
    if args.check:
        if not args.out.exists() or not same(json.loads(args.out.read_text()), data):
            print(f"{args.out} is stale: run .venv/bin/python tools/pavement-reference.py", file=sys.stderr)
            return 1
        return 0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(f"wrote {args.out.relative_to(ROOT) if args.out.is_relative_to(ROOT) else args.out}")
    return 0


def same(a, b, rel: float = 1e-8) -> bool:
    """Equal structure and text, numbers to `rel` (a few ulps of the written digits, across machines)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k], rel) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y, rel) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-300
    return a == b


if __name__ == "__main__":
    raise SystemExit(main())
