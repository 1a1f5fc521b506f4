"""pytest setup for the NumPy reference tests: the repo root and this folder on sys.path."""
import sys
from pathlib import Path

for folder in (Path(__file__).resolve().parents[2], Path(__file__).resolve().parent):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
