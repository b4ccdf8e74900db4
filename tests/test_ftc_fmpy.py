"""AerostatController.fmu and AerostatFTC.fmu in fmpy: both validate; the FTC's default
experiment is the paper's tracking run (section 4.2.3) and reaches the target with either
allocator under the paper's fault schedule given as an fmpy input table, the qp commands inside
the actuator limits; and Aerostat.fmu + AerostatController.fmu coupled by name in a Gauss-Seidel
master loop reproduce AerostatFTC.fmu bit for bit (same arithmetic in the same order, and the
master's step sizes t_{k+1} - t_k are those of the closed loop's own sample grid k Ts)."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import _env_path
from paper_scenario import PAPER_PHASES
from test_aerostat_fmpy import schedule

TS = 0.01
TARGET = (-20.0, -10.0, 30.0)  # the paper's P_c, z down

# Section 4.2.3: thrust offsets df (N) and angle offsets dmu (rad), stepping at 50 s and 100 s,
# read from the one copy of the schedule (`control/data/paper_faults.csv`) by the study script.
PAPER_FAULTS = PAPER_PHASES


def fault_values(t):
    """The paper's faults at time t, by FMU input name."""
    phase = [p for p in PAPER_FAULTS if p[0] <= t][-1]
    values = {}
    for i in range(4):
        values[f"fault.df[{i + 1}]"] = phase[1][i]
        values[f"fault.dmu[{i + 1}]"] = phase[2][i]
    return values


def paper_fault_table():
    rows = [(t0, fault_values(t0)) for t0, _, _ in PAPER_FAULTS]
    return schedule(rows, sorted(rows[0][1]))


@pytest.fixture(scope="session")
def ftc_fmu() -> str:
    return str(_env_path("FMU_DIR") / "AerostatFTC.fmu")


@pytest.fixture(scope="session")
def controller_fmu() -> str:
    return str(_env_path("FMU_DIR") / "AerostatController.fmu")


@pytest.mark.parametrize("name", ["AerostatController.fmu", "AerostatFTC.fmu"])
def test_validate_fmu_reports_no_problems(name):
    assert validate_fmu(str(_env_path("FMU_DIR") / name)) == []


COMMANDS = [f"f_cmd[{i}]" for i in range(1, 5)]


@pytest.mark.parametrize("allocator", ["pinv", "qp"])
def test_default_experiment_reaches_the_paper_target_under_the_paper_faults(ftc_fmu, allocator):
    md = read_model_description(ftc_fmu)
    variable = next(v for v in md.modelVariables if v.name == "allocator")
    item = next(int(i.value) for i in variable.declaredType.items if i.name == allocator)
    # The default experiment (0 to 200 s, step 0.01 s) with the setpoint's start values, the
    # paper's target.
    assert md.defaultExperiment.stopTime == "200.0"
    assert float(md.defaultExperiment.stepSize) == TS
    result = simulate_fmu(ftc_fmu, start_values={"allocator": item}, output_interval=TS,
                          input=paper_fault_table(),
                          output=["x", "y", "z", "alloc_status", "saturated"] + COMMANDS)
    assert len(result) == 20001
    end = result[-1]
    error = np.sqrt(sum((end[n] - c) ** 2 for n, c in zip("xyz", TARGET)))
    assert error < 0.5, f"{allocator}: final position error {error} m"
    # The status says which allocator ran: 3 pinv, 0 exact or 1 solved for qp.
    status = set(result["alloc_status"][1:])
    assert status == {3} if allocator == "pinv" else status <= {0, 1}
    if allocator == "qp":
        for name in COMMANDS:
            assert result[name].min() >= 0.0 and result[name].max() <= 20.0, name
    # The initial demand, M kp e = (82.8 * 2, 82.8 * 1, 111 * 1.5) N, is beyond the 4 x 20 N of
    # the propellers: the limits were reached, so the bound above was tested.
    assert result["saturated"].sum() > 100


class Slave:
    """One FMU instance through fmpy's low-level FMI 2.0 API, with its variables by name."""

    def __init__(self, path, name, tmp):
        self.md = read_model_description(path)
        self.dir = extract(path, unzipdir=str(Path(tmp) / name))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def names(self, causality, types=("Real", "Boolean", "Integer", "Enumeration")):
        return [v.name for v in self.md.modelVariables
                if v.causality == causality and v.type in types]

    def get(self, names, kind):
        vrs = [self.vars[n].valueReference for n in names]
        if kind == "Boolean":
            return self.fmu.getBoolean(vrs)
        if kind == "Real":
            return self.fmu.getReal(vrs)
        return self.fmu.getInteger(vrs)

    def set(self, names, values, kind):
        vrs = [self.vars[n].valueReference for n in names]
        if kind == "Boolean":
            self.fmu.setBoolean(vrs, [bool(v) for v in values])
        elif kind == "Real":
            self.fmu.setReal(vrs, [float(v) for v in values])
        else:
            self.fmu.setInteger(vrs, [int(v) for v in values])

    def outputs(self):
        """Every output by name (all three types)."""
        out = {}
        for kind in ("Real", "Boolean", "Integer"):
            types = ("Integer", "Enumeration") if kind == "Integer" else (kind,)
            names = self.names("output", types)
            out.update(zip(names, self.get(names, kind)))
        return out

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def connections(source, sink):
    """(names, kind) groups: the outputs of `source` that are inputs of `sink`, by name."""
    groups = []
    for kind in ("Real", "Boolean"):
        outs = set(source.names("output", (kind,)))
        names = [n for n in sink.names("input", (kind,)) if n in outs]
        groups.append((names, kind))
    return groups


def transfer(source, sink, groups):
    for names, kind in groups:
        if names:
            sink.set(names, source.get(names, kind), kind)


def run_coupled_and_ftc(plant_path, ctrl_path, ftc_path, tmp, seconds, allocator_item):
    """Steps the name-coupled pair (Gauss-Seidel) and the FTC side by side; returns their
    outputs after every step (the FTC's, the plant's, and the controller's sample of the
    step, read at its start)."""
    plant = Slave(plant_path, "plant", tmp)
    ctrl = Slave(ctrl_path, "ctrl", tmp)
    ftc = Slave(ftc_path, "ftc", tmp)
    for s in (ctrl, ftc):
        s.set(["allocator"], [allocator_item], "Integer")
    p_to_c, c_to_p = connections(plant, ctrl), connections(ctrl, plant)
    ftc_out, pair_out = [], []
    fault_names = sorted(fault_values(0.0))
    try:
        for k in range(round(seconds / TS)):
            t, t_next = k * TS, (k + 1) * TS
            faults = fault_values(t)
            values = [faults[n] for n in fault_names]
            transfer(plant, ctrl, p_to_c)
            c_out = ctrl.outputs()
            transfer(ctrl, plant, c_to_p)
            plant.set(fault_names, values, "Real")
            ftc.set(fault_names, values, "Real")
            for s in (plant, ctrl, ftc):
                s.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
            ftc_out.append(ftc.outputs())
            pair_out.append({**plant.outputs(), **c_out})
    finally:
        for s in (plant, ctrl, ftc):
            s.free()
    return ftc_out, pair_out


def test_plant_and_controller_coupled_by_name_reproduce_the_ftc(aerostat_fmu, controller_fmu,
                                                                ftc_fmu, tmp_path):
    # 60 s of the paper scenario with qp: the approach with saturated propellers and the
    # fault change at 50 s.
    ftc_out, pair_out = run_coupled_and_ftc(aerostat_fmu, controller_fmu, ftc_fmu, tmp_path,
                                            60.0, 2)
    names = list(ftc_out[0])
    assert set(names) == set(pair_out[0]), "the FTC's outputs are the plant's and the controller's"
    ftc = np.array([[row[n] for n in names] for row in ftc_out], dtype=float)
    pair = np.array([[row[n] for n in names] for row in pair_out], dtype=float)
    np.testing.assert_array_equal(ftc, pair)
    x = names.index("x")
    assert ftc[-1, x] < -10.0, "the aerostat is well on its way to x_c = -20 m"
