"""Aerostat.fmu in fmpy: it validates, reproduces the plant crate's own trajectory for the same
input schedule (faults switched on and off by fmpy input tables during the run), and reports the
fault forces of the paper's Fig. 3-7 conditions as derived by hand from eq (3), (4), (9)-(13)."""

import subprocess
from math import cos, pi, sin, sqrt

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

STEP = 0.01

STATE_AND_ACCEL = ["x", "y", "z", "psi", "u", "v", "w", "r", "udot", "vdot", "wdot", "rdot"]


def schedule(rows, names):
    """A piecewise-constant fmpy input table: `rows` are (t_start, {name: value}) phases; each
    phase is written as two rows (start and end) so that fmpy's linear interpolation holds the
    value, and a repeated time is a step change applied from that communication point on."""
    dtype = [("time", np.float64)] + [
        (n, np.bool_ if n.startswith("fault.stuck") else np.float64) for n in names
    ]
    table = []
    for k, (t0, values) in enumerate(rows):
        t1 = rows[k + 1][0] if k + 1 < len(rows) else t0 + 1000.0
        row = tuple(values.get(n, 0.0) for n in names)
        table.append((t0,) + row)
        table.append((t1,) + row)
    return np.array(table, dtype=dtype)


def write_csv(path, table):
    names = table.dtype.names
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in table:
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def test_validate_fmu_reports_no_problems(aerostat_fmu):
    assert validate_fmu(aerostat_fmu) == []


def test_fmpy_reproduces_the_plant_trajectory(aerostat_fmu, plant_trajectory, tmp_path):
    # Forward thrust on 1 and 2, turning moment from 3, wind from 2 s, then each fault type
    # switches on at a communication point (times are multiples of STEP).
    base = {"f_cmd[1]": 12.0, "f_cmd[2]": 12.0, "f_cmd[3]": 4.0, "f_cmd[4]": 9.0,
            "mu_cmd[1]": pi / 2, "mu_cmd[2]": pi / 2, "mu_cmd[3]": -pi / 3, "mu_cmd[4]": 0.2}
    phases = [
        (0.0, base),
        (1.0, {**base, "wind_x": 1.5, "wind_y": -0.5, "wind_z": 0.2}),
        (2.0, {**base, "wind_x": 1.5, "fault.df[1]": 3.0}),
        (3.0, {**base, "wind_x": 1.5, "fault.dmu[2]": pi / 18, "fault.e[3]": 0.3}),
        (4.0, {**base, "fault.stuck[4]": True, "fault.mu_stuck[4]": pi / 6}),
        (5.0, {**base, "f_cmd[1]": 25.0, "mu_cmd[4]": 7.0}),  # clipped thrust, wrapped angle
    ]
    names = sorted({n for _, v in phases for n in v})
    table = schedule(phases, names)
    stop = 6.0
    result = simulate_fmu(aerostat_fmu, stop_time=stop, output_interval=STEP, input=table,
                          output=STATE_AND_ACCEL)

    csv = tmp_path / "schedule.csv"
    write_csv(csv, table)
    out = subprocess.run([str(plant_trajectory), str(csv), str(STEP), str(stop)],
                         check=True, capture_output=True, text=True).stdout
    ref = np.genfromtxt(out.splitlines(), delimiter=",", names=True)

    assert len(result) == len(ref) == round(stop / STEP) + 1
    np.testing.assert_allclose(result["time"], ref["time"], rtol=0, atol=1e-12)
    for name in STATE_AND_ACCEL:
        # Same arithmetic in both runs: equal to round-off (in practice bit-equal).
        np.testing.assert_allclose(result[name], ref[name], rtol=1e-12, atol=1e-12,
                                   err_msg=name)
    # The run is not trivial: the aerostat moved and turned.
    assert abs(result["x"][-1]) > 0.1 and abs(result["psi"][-1]) > 1e-3


S2 = sqrt(2) / 2
RP = 2.81  # Table 1


def direct(dfh, dfv):
    """T of eq (4) applied to a fault on propeller 1 only: column 1 (horizontal) and 5 (vertical)."""
    return (S2 * dfh, -S2 * dfh, dfv, -RP * dfh)


# The paper's conditions (section 3.1): f_i = 20 N, mu_1 = mu_2 = pi/2, mu_3 = mu_4 = -pi/2, and
# faults on propeller 1. Nominal f_1H = 20 sin(pi/2) = 20, f_1V = -20 cos(pi/2) = 0.
# Fault forces (eq 9) are actual minus nominal, by hand:
CASES = [
    # (phase start, faults, dfH[1], dfV[1])
    (0.0, {}, 0.0, 0.0),
    # Fig. 3-5, type 1: df = 10 -> 30 sin(pi/2) - 20 = 10, vertical -10 cos(pi/2) = 0 (eq 5).
    (1.0, {"fault.df[1]": 10.0}, 10.0, 0.0),
    # type 2: dmu = pi/18 -> 20 sin(pi/2 + pi/18) - 20 = 20 (cos(pi/18) - 1),
    # vertical -20 cos(pi/2 + pi/18) = 20 sin(pi/18) (eq 6, exact).
    (2.0, {"fault.dmu[1]": pi / 18}, 20 * (cos(pi / 18) - 1), 20 * sin(pi / 18)),
    # type 3: stuck at pi/6 -> 20 sin(pi/6) - 20 = -10, -20 cos(pi/6) = -10 sqrt(3) (eq 7).
    (3.0, {"fault.stuck[1]": True, "fault.mu_stuck[1]": pi / 6}, -10.0, -10 * sqrt(3)),
    # type 4: e = 0.2 -> -0.2 * 20 = -4, vertical -0.2 * 0 = 0 (eq 8).
    (4.0, {"fault.e[1]": 0.2}, -4.0, 0.0),
    # Fig. 6-7, non-stuck combination (eq 10-11, exact): (1 - 0.2)(20 + 10) = 24 N at
    # pi/2 + pi/18: 24 cos(pi/18) - 20 and 24 sin(pi/18).
    (5.0, {"fault.df[1]": 10.0, "fault.dmu[1]": pi / 18, "fault.e[1]": 0.2},
     24 * cos(pi / 18) - 20, 24 * sin(pi / 18)),
    # stuck combination (eq 12-13): 24 N at pi/6: 24 sin(pi/6) - 20 = -8, -24 cos(pi/6).
    (6.0, {"fault.df[1]": 10.0, "fault.e[1]": 0.2, "fault.stuck[1]": True,
           "fault.mu_stuck[1]": pi / 6}, -8.0, -12 * sqrt(3)),
]


def test_fault_forces_of_the_papers_fig3_to_7_conditions(aerostat_fmu):
    command = {"f_cmd[1]": 20.0, "f_cmd[2]": 20.0, "f_cmd[3]": 20.0, "f_cmd[4]": 20.0,
               "mu_cmd[1]": pi / 2, "mu_cmd[2]": pi / 2, "mu_cmd[3]": -pi / 2,
               "mu_cmd[4]": -pi / 2}
    phases = [(t0, {**command, **faults}) for t0, faults, _, _ in CASES]
    names = sorted({n for _, v in phases for n in v})
    outputs = ["dfH[1]", "dfV[1]", "dfH[2]", "dfV[2]", "dFx", "dFy", "dFz", "dMpsi",
               "Fx", "Fy", "Fz", "Mpsi"]
    result = simulate_fmu(aerostat_fmu, stop_time=7.0, output_interval=STEP,
                          input=schedule(phases, names), output=outputs)
    for t0, faults, dfh, dfv in CASES:
        # A sample in the middle of the phase: the outputs of the step that held its inputs.
        k = int(np.argmin(np.abs(result["time"] - (t0 + 0.5))))
        row = result[k]
        assert row["dfH[1]"] == pytest.approx(dfh, abs=1e-9), (t0, faults)
        assert row["dfV[1]"] == pytest.approx(dfv, abs=1e-9), (t0, faults)
        assert row["dfH[2]"] == pytest.approx(0.0, abs=1e-12)
        assert row["dfV[2]"] == pytest.approx(0.0, abs=1e-12)
        got = (row["dFx"], row["dFy"], row["dFz"], row["dMpsi"])
        assert got == pytest.approx(direct(dfh, dfv), abs=1e-9), (t0, faults)
        # Nominal direct force of the command: fH = (20, 20, -20, -20), fV = 0, so
        # Fx = S2 (20 + 20 + 20 + 20) = 80 S2, Fy = S2 (-20 + 20 - 20 + 20) = 0, Fz = 0,
        # Mpsi = -Rp (20 + 20 - 20 - 20) = 0; the actual force adds the fault force.
        nominal = (80 * S2, 0.0, 0.0, 0.0)
        actual = (row["Fx"], row["Fy"], row["Fz"], row["Mpsi"])
        assert actual == pytest.approx(tuple(n + d for n, d in zip(nominal, got)), abs=1e-9)
