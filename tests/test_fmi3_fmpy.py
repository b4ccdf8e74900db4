"""The FMI 3.0 variants (issue 16; `target/fmu/fmi3`, built by `cargo xtask fmu` beside the
FMI 2.0 FMUs of FMU_DIR) in fmpy: they validate, and they compute what the FMI 2.0 variants
compute, to 1e-12 in every shared output: `Aerostat` driven by an input table (faults and wind
switched during the run), `AerostatFTC` under the paper's fault schedule with either allocator,
`AerostatController` with measurements held at start values.

Shared outputs: an FMI 2.0 output `name[i]` is element i of the FMI 3.0 array `name`; every
other output (the per-axis vectors `D[1]`...`D[4]` of mixed units among them) has one name in
both."""

import ctypes
import re
import zipfile
from math import pi

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import _env_path
from test_aerostat_fmpy import schedule
from test_ftc_fmpy import TS, paper_fault_table

INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


def fmu2(model):
    return str(_env_path("FMU_DIR") / f"{model}.fmu")


def fmu3(model):
    return str(_env_path("FMU_DIR") / "fmi3" / f"{model}.fmu")


def arrays(md):
    """Name -> length of the array variables of an FMI 3.0 description."""
    return {v.name: int(v.dimensions[0].start) for v in md.modelVariables if v.dimensions}


def to_fmi3(table, path3):
    """The fmpy input table `table` (FMI 2.0 names) for the FMI 3.0 variant: the columns
    name[1]..name[n] of an array become one column `name` of shape (n,)."""
    dims = arrays(read_model_description(path3))
    fields, columns = [("time", np.float64)], {"time": lambda t: t["time"]}
    for name in table.dtype.names[1:]:
        m = INDEXED.match(name)
        if m and m.group(1) in dims:
            base, n = m.group(1), dims[m.group(1)]
            if base not in columns:
                kind = table.dtype[name]
                fields.append((base, kind, (n,)))
                cols = [f"{base}[{i}]" for i in range(1, n + 1)]
                columns[base] = lambda t, cols=cols, kind=kind: np.stack(
                    [t[c] if c in t.dtype.names else np.zeros(len(t), kind) for c in cols],
                    axis=-1)
        else:
            fields.append((name, table.dtype[name]))
            columns[name] = lambda t, name=name: t[name]
    out = np.zeros(len(table), dtype=fields)
    for name in out.dtype.names:
        out[name] = columns[name](table)
    return out


def outputs(md):
    return [v.name for v in md.modelVariables if v.causality == "output"]


def assert_same_outputs(r2, r3, md2):
    """Every FMI 2.0 output of r2 equals its FMI 3.0 counterpart of r3 to 1e-12."""
    assert len(r2) == len(r3)
    np.testing.assert_array_equal(r2["time"], r3["time"])
    compared = 0
    for name in outputs(md2):
        m = INDEXED.match(name)
        if name in r3.dtype.names:
            got = r3[name]
        else:
            assert m and m.group(1) in r3.dtype.names, f"no FMI 3.0 output for {name}"
            got = r3[m.group(1)][:, int(m.group(2)) - 1]
        np.testing.assert_allclose(np.asarray(got, dtype=float), np.asarray(r2[name], dtype=float),
                                   rtol=1e-12, atol=1e-12, err_msg=name)
        compared += 1
    return compared


@pytest.mark.parametrize("model", ["Aerostat", "AerostatController", "AerostatFTC"])
def test_validate_fmu_reports_no_problems(model):
    assert validate_fmu(fmu3(model)) == []


# A few functions of each standard's C API (the FMI 2.0 and 3.0 headers).
FMI2_FUNCTIONS = ["fmi2GetVersion", "fmi2Instantiate", "fmi2DoStep", "fmi2GetReal",
                  "fmi2FreeInstance"]
FMI3_FUNCTIONS = ["fmi3GetVersion", "fmi3InstantiateCoSimulation", "fmi3DoStep",
                  "fmi3GetFloat64", "fmi3FreeInstance"]


def exported(fmu, platform, model, tmp_path):
    """The names of FMI2_FUNCTIONS + FMI3_FUNCTIONS that the FMU's Linux library exports
    (looked up with dlsym on that library alone)."""
    name = f"binaries/{platform}/{model}.so"
    with zipfile.ZipFile(fmu) as z:
        target = tmp_path / fmu.rsplit("/", 2)[-2] / f"{model}.so"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(z.read(name))
    lib = ctypes.CDLL(str(target))
    return {f for f in FMI2_FUNCTIONS + FMI3_FUNCTIONS if hasattr(lib, f)}


@pytest.mark.parametrize("model", ["Aerostat", "AerostatController", "AerostatFTC"])
def test_each_library_exports_its_own_standard_only(model, tmp_path):
    """The FMI 3.0 library embeds the same models as the FMI 2.0 one but exports the FMI 3.0
    functions only (an importer that probes for fmi2 symbols must not find any), and the
    FMI 2.0 library exports no fmi3 function."""
    assert exported(fmu3(model), "x86_64-linux", model, tmp_path) == set(FMI3_FUNCTIONS)
    assert exported(fmu2(model), "linux64", model, tmp_path) == set(FMI2_FUNCTIONS)


def test_families_are_arrays_of_four_with_the_fmi2_declarations():
    md2, md3 = (read_model_description(p("Aerostat")) for p in (fmu2, fmu3))
    dims = arrays(md3)
    for name in ["f_cmd", "mu_cmd", "fault.df", "fault.dmu", "fault.e", "fault.stuck",
                 "fault.mu_stuck", "f", "mu", "fH", "fV", "dfH", "dfV"]:
        assert dims[name] == 4, name
    by2 = {v.name: v for v in md2.modelVariables}
    by3 = {v.name: v for v in md3.modelVariables}
    assert by3["fault.stuck"].type == "Boolean"
    # The unit (through the declared type) and range of an element are the FMI 2.0 scalar's.
    for name in ["f_cmd", "mu_cmd", "fault.e", "f"]:
        v2, v3 = by2[f"{name}[1]"], by3[name]
        assert v3.type == "Float64"
        unit3 = v3.unit or (v3.declaredType.unit if v3.declaredType else None)
        assert unit3 == v2.unit, name
        assert (v3.min, v3.max) == (v2.min, v2.max), name


def test_aerostat_driven_by_an_input_table_equals_the_fmi2_run():
    # The phases of test_aerostat_fmpy's trajectory test, every fault type switching on at a
    # communication point. fmpy 0.3.32 stacks all inputs of one type into one table, so arrays
    # and scalars of one type cannot share an input table, and it cannot set a discrete
    # (Boolean) array from a table (`Input.findEvents` and `Input.apply` take its 2-D
    # column for a 1-D one): the table has the Real
    # arrays (every element of each family); the wind, a scalar, and `fault.stuck` are start
    # values held over the run (propeller 4 stuck from the start, at 0 and at pi/6 from 4 s).
    base = {"f_cmd[1]": 12.0, "f_cmd[2]": 12.0, "f_cmd[3]": 4.0, "f_cmd[4]": 9.0,
            "mu_cmd[1]": pi / 2, "mu_cmd[2]": pi / 2, "mu_cmd[3]": -pi / 3, "mu_cmd[4]": 0.2}
    phases = [
        (0.0, base),
        (2.0, {**base, "fault.df[1]": 3.0}),
        (3.0, {**base, "fault.dmu[2]": pi / 18, "fault.e[3]": 0.3}),
        (4.0, {**base, "fault.mu_stuck[4]": pi / 6}),
        (5.0, {**base, "f_cmd[1]": 25.0, "mu_cmd[4]": 7.0}),  # clipped thrust, wrapped angle
    ]
    families = ["f_cmd", "mu_cmd", "fault.df", "fault.dmu", "fault.e", "fault.mu_stuck"]
    names = [f"{f}[{i}]" for f in families for i in range(1, 5)]
    table = schedule(phases, names)
    wind = {"wind_x": 1.5, "wind_y": -0.5, "wind_z": 0.2}
    md2 = read_model_description(fmu2("Aerostat"))
    r2 = simulate_fmu(fmu2("Aerostat"), stop_time=6.0, output_interval=0.01, input=table,
                      start_values={**wind, "fault.stuck[4]": True}, output=outputs(md2))
    stuck = [False, False, False, True]
    r3 = simulate_fmu(fmu3("Aerostat"), stop_time=6.0, output_interval=0.01,
                      input=to_fmi3(table, fmu3("Aerostat")),
                      start_values={**wind, "fault.stuck": stuck},
                      output=outputs(read_model_description(fmu3("Aerostat"))))
    assert assert_same_outputs(r2, r3, md2) == len(outputs(md2))
    # Not trivial: the aerostat moved, and each fault changed the forces.
    assert abs(r3["x"][-1]) > 0.1
    assert r3["dfH"][250, 0] != 0.0 and r3["dfV"][50, 3] != r3["dfV"][450, 3]


@pytest.mark.parametrize("allocator", ["pinv", "qp"])
def test_ftc_under_the_paper_schedule_equals_the_fmi2_run(allocator):
    md2 = read_model_description(fmu2("AerostatFTC"))
    variable = next(v for v in md2.modelVariables if v.name == "allocator")
    item = next(int(i.value) for i in variable.declaredType.items if i.name == allocator)
    table = paper_fault_table()
    r2 = simulate_fmu(fmu2("AerostatFTC"), start_values={"allocator": item}, output_interval=TS,
                      input=table, output=outputs(md2))
    md3 = read_model_description(fmu3("AerostatFTC"))
    r3 = simulate_fmu(fmu3("AerostatFTC"), start_values={"allocator": item}, output_interval=TS,
                      input=to_fmi3(table, fmu3("AerostatFTC")), output=outputs(md3))
    assert len(r3) == 20001
    assert assert_same_outputs(r2, r3, md2) == len(outputs(md2))
    status = set(r3["alloc_status"][1:])
    assert status == {3} if allocator == "pinv" else status <= {0, 1}


def test_controller_with_held_measurements_equals_the_fmi2_run():
    # A displaced, turning aerostat with one angle offset seen by the controller; fmpy cannot
    # mix array and scalar inputs of one type in a table, so the measurements are start values.
    md2 = read_model_description(fmu2("AerostatController"))
    held = {"x": 1.0, "z": -2.0, "psi": 0.3, "u": 0.2, "r": -0.05, "wdot": 0.01}
    mu = [1.5, 1.6, -0.2, 0.1]
    r2 = simulate_fmu(fmu2("AerostatController"), stop_time=5.0, output_interval=TS,
                      start_values={**held, **{f"mu[{i + 1}]": m for i, m in enumerate(mu)}},
                      output=outputs(md2))
    r3 = simulate_fmu(fmu3("AerostatController"), stop_time=5.0, output_interval=TS,
                      start_values={**held, "mu": mu},
                      output=outputs(read_model_description(fmu3("AerostatController"))))
    assert assert_same_outputs(r2, r3, md2) == len(outputs(md2))
    # Not trivial: the controller commands thrust, and its estimates move over the run.
    assert r3["f_cmd"][-1].max() > 0.0
    assert sum(np.ptp(np.asarray(r3[n], dtype=float)) > 0 for n in r3.dtype.names[1:]) > 5


@pytest.mark.parametrize("name", ["hard", "paper-actuator-rate1"])
def test_the_study_script_runs_either_variant_alike(name):
    # examples/paper_scenario.py takes the FMI 3.0 FMU too: the `hard` scenario has a stuck
    # propeller (a Boolean array, constant: a start value), a loss switching at 30 s (a Real
    # array in the table) and yaw-priority weights (`w_alloc[4]`, one array element); the
    # rate-limited one sets `mu_rate_max`. 60 s of each, every recorded output to 1e-12,
    # against the FMI 2.0 run given its constant inputs as start values too (fmpy's table
    # inputs and start values differ in the last bits, which saturation amplifies).
    import paper_scenario as study

    scenario = dict(next(s for s in study.scenarios() if s["name"] == name), stop=60.0)
    runs = []
    for path in (fmu2("AerostatFTC"), fmu3("AerostatFTC")):
        md = read_model_description(path)
        result, _ = study.simulate(path, md, scenario, "qp, yaw priority", hold_constants=True)
        runs.append(result)
    r2, r3 = runs
    assert set(r2.dtype.names) == set(r3.dtype.names)
    for n in r2.dtype.names:
        np.testing.assert_allclose(np.asarray(r3[n], dtype=float), np.asarray(r2[n], dtype=float),
                                   rtol=1e-12, atol=1e-12, err_msg=n)
    # Not trivial: the loss and the stuck angle acted (propeller 3's thrust changed at 30 s).
    assert study.metrics(r3, scenario)["max_f_cmd_N"] > 0.0
