"""Rate-limited servos (issue 13) through AerostatFTC.fmu in fmpy: the paper scenario with tilt
servos of at most 1 rad/s, qp told the rate (the FTC's nominal model shares the plant's
`mu_rate_max`) against pinv, which the plant's servos limit after the fact.

The bounds come from the rate itself: with Ts = 0.01 s a servo of 1 rad/s turns at most 0.01 rad
per sample, and qp must never command more; the plant's actual angles may never move faster
than the rate except where the fault schedule switches an angle offset on (an instantaneous
fault, as in the paper)."""

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from test_ftc_fmpy import TARGET, TS, ftc_fmu, paper_fault_table  # noqa: F401
from paper_scenario import PAPER_PHASES

RATE = 1.0  # rad/s
IDX = range(1, 5)
OUTPUTS = (["x", "y", "z"] + [f"mu_cmd[{i}]" for i in IDX] + [f"mu[{i}]" for i in IDX])


def items(md, name):
    variable = next(v for v in md.modelVariables if v.name == name)
    return {i.name: int(i.value) for i in variable.declaredType.items}


def run(path, allocator, rate=None):
    md = read_model_description(path)
    start = {
        "allocator": items(md, "allocator")[allocator],
        "compensation": items(md, "compensation")["actuator"],
        "fault_knowledge": items(md, "fault_knowledge")["told"],
    }
    if rate is not None:
        start["mu_rate_max"] = rate
    return simulate_fmu(path, start_values=start, output_interval=TS,
                        input=paper_fault_table(), output=OUTPUTS)


def position_error(result):
    pos = np.stack([result[n] for n in "xyz"], axis=1)
    return np.linalg.norm(pos - np.array(TARGET), axis=1)


def turns(result, prefix):
    """|change| of each propeller's angle over each output interval (the sample period)."""
    mu = np.stack([result[f"{prefix}[{i}]"] for i in IDX], axis=1)
    return np.abs(np.angle(np.exp(1j * np.diff(mu, axis=0))))


def fault_steps(result):
    """Output intervals in which the schedule switches an angle offset (the actual angle then
    jumps by the offset's change: a fault, not the servo)."""
    t = result["time"]
    starts = [p[0] for p in PAPER_PHASES[1:]]
    # An input set at a communication point acts from that point on: the jump shows in the
    # interval that starts there.
    return np.array([any(t[k] - 1e-9 <= s < t[k + 1] - 1e-9 for s in starts)
                     for k in range(len(t) - 1)])


@pytest.fixture(scope="module")
def runs(ftc_fmu):  # noqa: F811
    return {
        "qp": run(ftc_fmu, "qp", RATE),
        "qp unlimited": run(ftc_fmu, "qp"),
        "pinv": run(ftc_fmu, "pinv", RATE),
    }


def test_qp_told_the_rate_commands_only_angles_the_servo_can_follow(runs):
    r = runs["qp"]
    err = position_error(r)
    assert err[-1] < 0.1, f"final position error {err[-1]} m"
    cmd = turns(r, "mu_cmd")
    # At most mu_rate_max * Ts per sample, everywhere.
    assert cmd.max() <= RATE * TS + 1e-9, cmd.max()
    # No sample-rate relay: no command turns by more than 90 degrees in a sample.
    assert int(np.sum(cmd > math.pi / 2)) == 0
    # Servo travel, averaged over the 200 s.
    duration = r["time"][-1] - r["time"][0]
    assert np.sum(cmd) / duration <= 0.5, np.sum(cmd) / duration
    # Tracking within 20 % of the unlimited servo's RMS position error.
    rms = math.sqrt(np.mean(err**2))
    rms_free = math.sqrt(np.mean(position_error(runs["qp unlimited"]) ** 2))
    assert rms <= 1.2 * rms_free, (rms, rms_free)


@pytest.mark.parametrize("allocator", ["qp", "pinv"])
def test_the_plant_servos_never_turn_faster_than_their_rate(runs, allocator):
    r = runs[allocator]
    moved = turns(r, "mu")
    steps = fault_steps(r)
    assert steps.sum() == 2  # 50 s and 100 s
    assert moved[~steps].max() <= RATE * TS * (1 + 1e-9) + 1e-12, moved[~steps].max()


def test_pinv_ignores_the_rate_and_the_plant_limits_it(runs):
    # The paper's pseudo-inverse does not know the rate: its commands jump by far more than a
    # servo turns in a sample (the plant's servos then lag behind, test above).
    cmd = turns(runs["pinv"], "mu_cmd")
    assert cmd.max() > 10 * RATE * TS, cmd.max()


def test_a_rate_too_low_to_turn_holds_the_angles_and_says_so(ftc_fmu):  # noqa: F811
    # 1e-9 rad/s: qp may turn 1e-11 rad per sample, below the allocator's degenerate rate
    # (1e-9 rad). Every angle command stays where it started (0: up), every output is finite,
    # and turn_limited reports the held propellers.
    md = read_model_description(ftc_fmu)
    start = {"allocator": items(md, "allocator")["qp"], "mu_rate_max": 1e-9}
    names = [f"mu_cmd[{i}]" for i in IDX] + [f"turn_limited[{i}]" for i in IDX]
    r = simulate_fmu(ftc_fmu, start_values=start, stop_time=5.0, output_interval=TS,
                     output=["x", "y", "z"] + names)
    for i in IDX:
        assert np.all(r[f"mu_cmd[{i}]"] == 0.0)
        assert np.all(r[f"turn_limited[{i}]"][1:])
    assert all(np.all(np.isfinite(r[n])) for n in ("x", "y", "z"))
