"""The vectoring servos of Aerostat.fmu (issue 13) in fmpy, against closed forms: a quarter turn
at 1 rad/s takes pi/2 s, the lag has its time constant, the servo angles are part of the FMU
state, and bad servo parameters are refused with a sentence."""

import math
import shutil

import numpy as np
import pytest
from fmpy import extract, instantiate_fmu, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from test_aerostat_fmpy import schedule

STEP = 0.01


def quarter_turn_table():
    """mu_cmd = 0 until 1 s, then pi/2 on every propeller; 10 N each."""
    names = [f"f_cmd[{i}]" for i in range(1, 5)] + [f"mu_cmd[{i}]" for i in range(1, 5)]
    thrust = {f"f_cmd[{i}]": 10.0 for i in range(1, 5)}
    turned = dict(thrust, **{f"mu_cmd[{i}]": math.pi / 2 for i in range(1, 5)})
    return schedule([(0.0, thrust), (1.0, turned)], names)


def test_a_quarter_turn_at_one_rad_per_second_takes_half_pi_seconds(aerostat_fmu):
    r = simulate_fmu(aerostat_fmu, stop_time=4.0, output_interval=STEP,
                     start_values={"mu_rate_max": 1.0}, input=quarter_turn_table(),
                     output=["mu[1]", "mu[4]"])
    t = r["time"]
    expected = np.clip(t - 1.0, 0.0, math.pi / 2)
    for name in ("mu[1]", "mu[4]"):
        assert np.max(np.abs(r[name] - expected)) < 1e-9, name
    # Unlimited (the default): the angle is the command from the step at 1 s on (the output
    # recorded at 1 s is the one before the input changed).
    r = simulate_fmu(aerostat_fmu, stop_time=2.0, output_interval=STEP,
                     input=quarter_turn_table(), output=["mu[1]"])
    assert np.all(r["mu[1]"][r["time"] > 1.0] == math.pi / 2)


def test_the_lag_has_its_time_constant(aerostat_fmu):
    # No rate limit, tau = 0.5 s: 1 - exp(-(t - 1) / tau) of the quarter turn.
    tau = 0.5
    r = simulate_fmu(aerostat_fmu, stop_time=4.0, output_interval=STEP,
                     start_values={"servo_tau": tau}, input=quarter_turn_table(),
                     output=["mu[2]"])
    t = r["time"]
    expected = math.pi / 2 * (1.0 - np.exp(-np.clip(t - 1.0, 0.0, None) / tau))
    assert np.max(np.abs(r["mu[2]"] - expected)) < 1e-9


class Plant:
    def __init__(self, path, tmp, start):
        md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.dir = extract(path, unzipdir=str(tmp / "aerostat"))
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                             modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName="servo")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.set(start)
        self.fmu.exitInitializationMode()
        self.t = 0.0

    def set(self, values):
        self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def run(self, seconds):
        for _ in range(round(seconds / STEP)):
            self.fmu.doStep(self.t, STEP)
            self.t += STEP

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def test_the_servo_angles_are_part_of_the_fmu_state(aerostat_fmu, tmp_path):
    p = Plant(aerostat_fmu, tmp_path, {"mu_rate_max": 1.0})
    try:
        p.set({f"mu_cmd[{i}]": 3.0 for i in range(1, 5)} | {"f_cmd[1]": 10.0})
        p.run(0.5)  # half-way: the servos are at 0.5 rad, turning
        saved = p.fmu.getFMUstate()
        blob = p.fmu.serializeFMUstate(saved)
        t_saved = p.t
        p.run(0.5)
        after = p.get(["mu[1]", "x", "w"])
        assert abs(after[0] - 1.0) < 1e-12
        for state in (saved, p.fmu.deSerializeFMUstate(blob)):
            p.fmu.setFMUstate(state)
            p.t = t_saved
            assert abs(p.get(["mu[1]"])[0] - 0.5) < 1e-12
            p.run(0.5)
            assert p.get(["mu[1]", "x", "w"]) == after
    finally:
        p.free()


# fmpy routes every FMI 2.0 logger through one native proxy that remembers only the last Python
# logger handed to it: the logger and the instance's callbacks stay alive for the whole session,
# or the next instance that logs would call freed memory (campaign/worker.py does the same).
MESSAGES = []
_KEEP = []


def _logger(component, instance, status, category, message):
    MESSAGES.append(message.decode() if isinstance(message, bytes) else str(message))


# 0 is inside the FMI range [0, INF] and refused by the plant at initialisation; a negative
# rate is refused by the setter already.
@pytest.mark.parametrize("rate, words", [(0.0, "> 0"), (-1.0, "outside its range")])
def test_a_non_positive_rate_is_refused_with_a_sentence(aerostat_fmu, rate, words, tmp_path):
    md = read_model_description(aerostat_fmu)
    unzipdir = extract(aerostat_fmu, unzipdir=str(tmp_path / "refused"))
    fmu = instantiate_fmu(unzipdir, md, fmi_type="CoSimulation", logger=_logger)
    _KEEP.append(fmu.callbacks)
    MESSAGES.clear()
    try:
        with pytest.raises(Exception):
            simulate_fmu(unzipdir, stop_time=0.1, start_values={"mu_rate_max": rate},
                         model_description=md, fmu_instance=fmu, fmi_type="CoSimulation")
    finally:
        fmu.freeInstance()
    text = " ".join(MESSAGES)
    assert "mu_rate_max" in text and words in text, text


def test_a_negative_lag_is_refused_when_set(aerostat_fmu, tmp_path):
    md = read_model_description(aerostat_fmu)
    variable = next(v for v in md.modelVariables if v.name == "servo_tau")
    assert variable.min == "0.0"
    with pytest.raises(Exception):
        Plant(aerostat_fmu, tmp_path, {"servo_tau": -0.1})
