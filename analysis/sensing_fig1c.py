"""Redraw the paper's Fig. 1(c): the maximum uncertainty-region area over true target
positions for a camera estimated at ``[0, 0, 5]`` m, level, ±5 px, with the Section VII-A pose
bounds and the default 640x480 / 60 degree camera (the paper states neither the camera nor the
pose bounds of Fig. 1(c)).

``python analysis/sensing_fig1c.py [--grid N]`` writes ``benchmarks/results/sensing_fig1c.png``,
``.svg`` and ``.json`` (the same as ``mgc sensing-map --grid N --out FILE``); the tests call
:func:`fig1c` on a small grid.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from mgc.files import write_text_atomic
from mgc.sensing import SensingMap, plot_uncertainty_map, uncertainty_map

RESULTS = Path(__file__).resolve().parent.parent / "benchmarks" / "results"


def fig1c(*, grid: int = 41, out: Path | None = None, formats=(".png", ".svg")
          ) -> tuple[SensingMap, list[Path]]:
    """The Fig. 1(c) map and, with ``out`` (a path without extension), its figures."""
    smap = uncertainty_map(grid=grid)
    written = [plot_uncertainty_map(smap, Path(f"{out}{ext}")) for ext in formats] if out else []
    return smap, written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=41)
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    smap, written = fig1c(grid=args.grid, out=RESULTS / "sensing_fig1c")
    doc = smap.to_dict()
    doc["figures"] = [p.name for p in written]
    doc["seconds"] = time.perf_counter() - t0
    write_text_atomic(RESULTS / "sensing_fig1c.json", json.dumps(doc) + "\n")
    s = smap.summary()
    print(f"wrote {', '.join(doc['figures'])}: area {s['min_area_m2']:.3f}-{s['max_area_m2']:.3f} "
          f"m^2 over {s['points_in_view']} targets ({doc['seconds']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
