"""Aerostat.fmu in a second engine, Ecos (the C++ co-simulation engine behind `ecospy`): it
loads and steps the same FMU, and its trajectory agrees with fmpy's for the same inputs (up to
the round-off of how each engine accumulates time), with the stuck-fault forces of eq (7)."""

from math import pi, sqrt

import numpy as np
import pytest
from ecospy import EcosSimulation, EcosSimulationStructure
from fmpy import simulate_fmu

STEP = 0.01
INPUTS = {"f_cmd[1]": 20.0, "f_cmd[2]": 10.0, "mu_cmd[1]": pi / 2, "mu_cmd[2]": pi / 4,
          "fault.mu_stuck[1]": pi / 6}
OUTPUTS = ["x", "y", "z", "psi", "u", "v", "w", "r", "dfH[1]", "fV[1]"]


def test_ecos_runs_the_fmu_like_fmpy(aerostat_fmu):
    n_steps = 200
    with EcosSimulationStructure() as ss:
        ss.add_model("plant", aerostat_fmu)
        with EcosSimulation(structure=ss, step_size=STEP) as sim:
            sim.init()
            for name, value in INPUTS.items():
                sim.set_real(f"plant::{name}", value)
            sim.set_bool("plant::fault.stuck[1]", True)
            sim.step(n_steps)
            ecos = {name: sim.get_real(f"plant::{name}") for name in OUTPUTS}
            assert sim.get_time() == pytest.approx(n_steps * STEP, rel=1e-12)
            sim.terminate()

    start = dict(INPUTS, **{"fault.stuck[1]": True})
    ref = simulate_fmu(aerostat_fmu, stop_time=n_steps * STEP, output_interval=STEP,
                       start_values=start, output=OUTPUTS)[-1]
    for name in OUTPUTS:
        assert ecos[name] == pytest.approx(ref[name], rel=1e-9, abs=1e-12), name
    # Stuck at pi/6 with 20 N commanded at pi/2 (eq 7): dfH = 20 (sin(pi/6) - 1) = -10,
    # fV = -20 cos(pi/6) = -10 sqrt(3).
    assert ecos["dfH[1]"] == pytest.approx(-10.0, abs=1e-12)
    assert ecos["fV[1]"] == pytest.approx(-10 * sqrt(3), abs=1e-12)
    # Propeller 2 at pi/4 pushes forward and up with propeller 1's 10 N forward (stuck):
    # the aerostat has moved forward.
    assert ecos["x"] > 0.01
    assert np.isfinite(list(ecos.values())).all()
