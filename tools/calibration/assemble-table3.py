#!/usr/bin/env python3
"""tools/calibration/table3.calibrated.json: the calibration file of table 3's road (docs/calibration.md "Table 3"),
assembled from the runs' outputs, one layer from each: the asphalt and the subgrade from `npm run calibrate --
tools/calibration/table3.json --only NAME --out tools/calibration/table3.NAME.calibrated.json`, the base from the
closest probe (tools/calibration/probe-8e9.json: nu' met, E' not). The tool's format (tools/calibrate.ts), each
layer's `source` naming the file it comes from. Usage: python3 tools/calibration/assemble-table3.py
"""
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
SOURCES = {"asphalt": "table3-gap15.asphalt.calibrated.json", "base": "probe-8e9.base.calibrated.json",
           "subgrade": "table3.subgrade.calibrated.json"}

out = {"format": "dem2d-calibration", "version": 1,
       "spec": "the pavement's layers to the seed's table 3 (Dondi et al. 2007), plane strain: assembled (docs/calibration.md, Table 3)",
       "method": None, "materials": {}, "bonds": {}, "calibration": {}}
for layer, name in SOURCES.items():
    part = json.loads((HERE / name).read_text())
    out["method"] = part["method"]
    out["materials"][layer] = part["materials"][layer]
    if layer in part["bonds"]:
        out["bonds"][layer] = part["bonds"][layer]
    out["calibration"][layer] = {"source": f"tools/calibration/{name}", **part["calibration"][layer]}
(HERE / "table3.calibrated.json").write_text(json.dumps(out, indent=1) + "\n")
print(f"wrote {HERE / 'table3.calibrated.json'}")
