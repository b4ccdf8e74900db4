#!/usr/bin/env python3
"""Benchmark (not a test, run by `cargo xtask bench-ftc`): the real-time factor of the paper's
tracking scenario (200 s at 0.01 s, the thrust and angle offsets of section 4.2.3 as an input table) through
AerostatFTC.fmu in fmpy's `simulate_fmu`, for allocator = pinv and qp, best of 3 runs,
recording the position and yaw only.

Usage: fmpy_ftc.py path/to/AerostatFTC.fmu"""

import contextlib
import io
import sys
import time
from pathlib import Path

import fmpy
from fmpy.model_description import read_model_description
from numpy.lib.recfunctions import repack_fields

# The paper's scenario lives in examples/paper_scenario.py (one copy, shared with the main job
# and the tests). Run as a script, only this file's folder (bench/) is on sys.path, whatever the
# working directory, so the examples folder is added relative to this file.
sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "examples"))

from paper_scenario import PAPER_TARGET, enum_items, input_table, scenarios  # noqa: E402

REPEATS = 3


def main(path):
    md = read_model_description(path)
    items = enum_items(md)
    paper = next(s for s in scenarios() if s["name"] == "paper")
    # Only the inputs the paper's schedule changes (the others keep their start values).
    full = input_table(paper["phases"], paper["stop"], PAPER_TARGET)
    names = ["time"] + [n for n in full.dtype.names if n.startswith(("fault.df", "fault.dmu"))]
    table = repack_fields(full[names])
    print(f"AerostatFTC.fmu in fmpy simulate_fmu: {paper['stop']:.0f} s at 0.01 s, best of {REPEATS}")
    for alloc in ("pinv", "qp"):
        walls = []
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            # fmpy warns once per input left out of the table; those keep their start values.
            with contextlib.redirect_stdout(io.StringIO()):
                fmpy.simulate_fmu(
                    path,
                    stop_time=paper["stop"],
                    output_interval=0.01,
                    start_values={"allocator": items["allocator"][alloc]},
                    input=table,
                    output=["x", "y", "z", "psi"],
                    model_description=md,
                )
            walls.append(time.perf_counter() - t0)
        best = min(walls)
        print(f"  {alloc:5} wall {best * 1e3:8.1f} ms   real-time factor {paper['stop'] / best:6.0f}x")


if __name__ == "__main__":
    main(sys.argv[1])
