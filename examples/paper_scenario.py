#!/usr/bin/env python3
"""The paper's tracking scenario and the pinv-against-qp saturation study, run through
AerostatFTC.fmu in fmpy (Chen et al., 2022, section 4.2.3).

For each scenario and each allocator variant (`allocator` = pinv; qp with equal axis weights;
qp with yaw priority, `w_alloc[4]` = 10) the closed-loop FMU is simulated with its faults given
as an fmpy input table; the script writes the paper's Fig. 9-13 for the paper scenario and for
its twin with actuator compensation, one tracking figure per scenario, the identification in
wind (offsets, losses and wind estimated with `fault_knowledge = estimated`, against the truth;
`wind_estimated_identification_qp.png`), and a summary table (Markdown and JSON) with a row
per scenario, allocator and fault knowledge (`told`, the paper's setting, or `estimated`) of

- RMS position error, m, and RMS yaw error, deg, over the run;
- peak alloc_error: the largest `alloc_error`, the W-weighted norm of achieved minus demanded
  force, N (so the yaw-priority variant counts its yaw error ten times);
- time at the thrust limit: how long some thrust command sat at f_max = 20 N, s (the
  allocator's own `saturated` flag also counts a propeller held above the force it should make
  by a positive thrust offset, which lasts whole fault phases);
- settling time: the last time the position error exceeded 2 % of the initial distance, s
  (the run's end if it never settles);
- angle reversals: how many times an angle command turned by more than 90 degrees from one
  sample to the next, over all propellers, and the servo travel, the total angle the commands
  swept per second of the run (rad/s): a relay at the sample rate shows in both.

Usage: paper_scenario.py --fmu target/fmu/AerostatFTC.fmu --out out/

`--fmu` takes either variant: the FMI 2.0 FMU or the FMI 3.0 one (`target/fmu/fmi3/`), whose
per-propeller families are arrays (`f_cmd` of length 4 for `f_cmd[1]` ... `f_cmd[4]`): the
script then hands fmpy the time-varying Real families as array columns and every constant
input as a start value (fmpy 0.3.32 cannot mix array and scalar inputs of one type in a table,
nor set a Boolean array from one), and reads the arrays back under the FMI 2.0 names.
"""

import argparse
import csv
import json
import math
import pathlib
import re
import time

import sys

import numpy as np
import fmpy
from fmpy.model_description import read_model_description

# The Enumeration items by name, as the fault campaign reads them (one copy, in campaign/).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from campaign.configurations import enum_items  # noqa: E402

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

N = 4
IDX = range(1, N + 1)

# Section 4.2.3: thrust offsets (N) and angle offsets (rad) stepping at 50 s and 100 s, from the
# one copy of the schedule that the Rust code reads too (`control::paper_faults`).
PAPER_CSV = pathlib.Path(__file__).resolve().parent.parent / "control" / "data" / "paper_faults.csv"


def read_phases(path):
    """[(start time, [df_1..4], [dmu_1..4]), ...] of a phase table."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    pick = lambda r, name: [float(r[f"{name}[{i}]"]) for i in range(1, 5)]  # noqa: E731
    return [(float(r["time"]), pick(r, "fault.df"), pick(r, "fault.dmu")) for r in rows]


PAPER_PHASES = read_phases(PAPER_CSV)
PAPER_TARGET = (-20.0, -10.0, 30.0, 0.0)
F_MAX = 20.0  # N, section 2.3; the FMU's default f_max
SERVO_RATE = 1.0  # rad/s, the rate-limited scenarios' mu_rate_max


def scenarios():
    """The study's scenarios: the paper's, and a harder one that saturates for longer."""
    paper = dict(
        name="paper",
        title="paper scenario: target (-20, -10, 30, 0), fault schedule of section 4.2.3",
        target=PAPER_TARGET,
        stop=200.0,
        phases=[(t, df, dmu, {}) for t, df, dmu in PAPER_PHASES],
        compensation="force",
        knowledge="told",
        wind=(0.0, 0.0, 0.0),
        figures=True,
    )
    # The same with the faults compensated at the actuators (the allocator is told the
    # estimated offsets): qp then knows each propeller's thrust floor and keeps it from
    # reversing (its floor cut), where pinv, and force-level compensation, chatter.
    paper_actuator = dict(
        paper,
        name="paper-actuator",
        title="paper scenario, faults compensated at the actuators",
        compensation="actuator",
    )
    # Harder: a three times larger step, propeller 2 stuck at pi/6 from the start and
    # propeller 3 losing half its thrust at 30 s, on top of the paper's offsets. The controller
    # is told of the stuck angle and the efficiency loss (compensation `actuator`), so both
    # allocators correct each propeller; only qp also respects what the faulty propellers can
    # still deliver.
    stuck = {"fault.stuck[2]": True, "fault.mu_stuck[2]": math.pi / 6}
    hard = dict(
        name="hard",
        title="harder: target (-60, -30, 60, 0), propeller 2 stuck at pi/6, e3 = 0.5 from 30 s",
        target=(-60.0, -30.0, 60.0, 0.0),
        stop=300.0,
        phases=[
            (0.0, PAPER_PHASES[0][1], PAPER_PHASES[0][2], dict(stuck)),
            (30.0, PAPER_PHASES[0][1], PAPER_PHASES[0][2], dict(stuck, **{"fault.e[3]": 0.5})),
            (50.0, PAPER_PHASES[1][1], PAPER_PHASES[1][2], dict(stuck, **{"fault.e[3]": 0.5})),
            (100.0, PAPER_PHASES[2][1], PAPER_PHASES[2][2], dict(stuck, **{"fault.e[3]": 0.5})),
        ],
        compensation="actuator",
        knowledge="told",
        wind=(0.0, 0.0, 0.0),
        figures=False,
    )
    # Identification in wind (issue 11): the paper's schedule in a steady wind (2, -1, 0) m/s,
    # actuator compensation, the controller told the faults (and not the wind) against the
    # controller that estimates offsets, losses, stuck angles and the wind itself.
    wind = dict(paper_actuator, wind=(2.0, -1.0, 0.0), figures=False)
    in_wind = "paper schedule in a steady wind (2, -1, 0) m/s"
    wind_told = dict(wind, name="wind-told", title=in_wind + ", faults told (wind not)")
    wind_estimated = dict(wind, name="wind-estimated", knowledge="estimated", identification=True)
    wind_estimated["title"] = in_wind + ", faults and wind estimated"
    # Servos that turn at most 1 rad/s (issue 13; a realistic tilt servo; the FMU's default is
    # the paper's instantaneous actuator): the plant limits every allocator's angles, and qp
    # (told the rate through the nominal model) only commands angles the servo can follow.
    rate = dict(params={"mu_rate_max": SERVO_RATE}, angle_figure=True)
    rate_titles = f", servos at most {SERVO_RATE:g} rad/s"
    rated = [
        dict(s, name=s["name"] + "-rate1", title=s["title"] + rate_titles, figures=False, **rate)
        for s in (paper, paper_actuator, hard)
    ]
    return [paper, paper_actuator, hard, wind_told, wind_estimated] + rated


def input_table(phases, stop, target, wind=(0.0, 0.0, 0.0)):
    """fmpy input table of every input: the fault schedule, with each step given as two rows at
    the same time (fmpy applies the right-hand value at a discontinuity), the constant setpoint
    and the constant wind (inertial, m/s)."""
    constant = dict(zip(["x_c", "y_c", "z_c", "psi_c"], target))
    constant.update(dict(zip(["wind_x", "wind_y", "wind_z"], wind)))
    names = list(constant) + [f"fault.df[{i}]" for i in IDX] + [f"fault.dmu[{i}]" for i in IDX]
    names += [f"fault.e[{i}]" for i in IDX] + [f"fault.mu_stuck[{i}]" for i in IDX]
    bools = [f"fault.stuck[{i}]" for i in IDX]
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names] + [(b, np.bool_) for b in bools]

    def row(t, df, dmu, extra):
        values = dict(constant)
        values.update({f"fault.df[{i}]": df[i - 1] for i in IDX})
        values.update({f"fault.dmu[{i}]": dmu[i - 1] for i in IDX})
        values.update({f"fault.e[{i}]": 0.0 for i in IDX})
        values.update({f"fault.mu_stuck[{i}]": 0.0 for i in IDX})
        values.update({b: False for b in bools})
        values.update(extra)
        return tuple([t] + [values[n] for n in names] + [values[b] for b in bools])

    rows = []
    for k, (t, df, dmu, extra) in enumerate(phases):
        if k > 0:
            prev = phases[k - 1]
            rows.append(row(t, prev[1], prev[2], prev[3]))
        rows.append(row(t, df, dmu, extra))
    last = phases[-1]
    rows.append(row(stop, last[1], last[2], last[3]))
    return np.array(rows, dtype=dtype)


def true_offsets(phases, t):
    """The thrust offsets of the schedule at the times t (for Fig. 12)."""
    out = np.zeros((len(t), N))
    for start, df, _dmu, _extra in phases:
        out[t >= start] = df
    return out


OUTPUTS = (
    ["x", "y", "z", "psi", "alloc_error", "saturated", "alloc_status"]
    + [f"f_cmd[{i}]" for i in IDX]
    + [f"mu_cmd[{i}]" for i in IDX]
    + [f"f[{i}]" for i in IDX]
    + [f"mu[{i}]" for i in IDX]
    + [f"d_hat[{i}]" for i in IDX]
    + [f"D[{j}]" for j in IDX]
    + ["dFx", "dFy", "dFz", "dMpsi"]
    + [f"e_hat[{i}]" for i in IDX]
    + ["wind_hat_x", "wind_hat_y", "wind_hat_z"]
)


# The allocator variants compared: the paper's pseudo-inverse, the Clarabel allocator with equal
# axis weights, and the Clarabel allocator with yaw given priority (W = diag(1, 1, 1, 10)).
VARIANTS = {
    "pinv": ("pinv", {}),
    "qp": ("qp", {}),
    "qp, yaw priority": ("qp", {"w_alloc[4]": 10.0}),
}


INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


def is_fmi3(md):
    return md.fmiVersion.startswith("3")


def array_starts(md):
    """FMI 3.0: name -> start values (a list) of each array variable."""
    out = {}
    for v in md.modelVariables:
        if v.dimensions:
            n = int(v.dimensions[0].start)
            start = (v.start or "").split() or ["0"] * n
            kind = bool if v.type == "Boolean" else float
            out[v.name] = [kind(x not in ("false", "0")) if kind is bool else float(x)
                           for x in start]
    return out


def fmi3_start_values(start_values, md):
    """FMI 2.0 start values (`w_alloc[4]` = 10) as FMI 3.0 ones (`w_alloc` = [1, 1, 1, 10]):
    an element of an array sets that element, the others keep their start values."""
    arrays = array_starts(md)
    out = {}
    for name, value in start_values.items():
        m = INDEXED.match(name)
        if m and m.group(1) in arrays:
            base = m.group(1)
            out.setdefault(base, list(arrays[base]))[int(m.group(2)) - 1] = value
        else:
            out[name] = value
    return out


def held_constants(table, keep):
    """(the table's columns for which `keep(name)` holds, the other columns as start values);
    ValueError naming a column that is not kept and varies over the run."""
    constants = {}
    for name in table.dtype.names[1:]:
        if keep(name):
            continue
        if not np.all(table[name] == table[name][0]):
            raise ValueError(f"input {name} varies over the run: fmpy cannot feed it to an "
                             "FMI 3.0 FMU beside its arrays")
        constants[name] = table[name][0].item()
    kept = ["time"] + [n for n in table.dtype.names[1:] if keep(n)]
    return np.array(table[kept]), constants


def fmi3_inputs(table, md):
    """An FMI 2.0 input table for the FMI 3.0 variant: (array table, start values). The Real
    families become array columns; every other column must be constant over the run and
    becomes a start value (ValueError naming it otherwise)."""
    arrays = array_starts(md)
    types = {v.name: v.type for v in md.modelVariables}

    def family(name):
        m = INDEXED.match(name)
        return bool(m) and m.group(1) in arrays and types[m.group(1)] == "Float64"

    kept, constants = held_constants(table, family)
    families = {}
    for name in kept.dtype.names[1:]:
        m = INDEXED.match(name)
        families.setdefault(m.group(1), {})[int(m.group(2))] = name
    fields = [("time", np.float64)] + [(b, np.float64, (len(arrays[b]),)) for b in families]
    out = np.zeros(len(table), dtype=fields)
    out["time"] = table["time"]
    for base, columns in families.items():
        full = np.tile(np.array(arrays[base], dtype=float), (len(table), 1))
        for k, name in columns.items():
            full[:, k - 1] = table[name]
        out[base] = full
    return out, fmi3_start_values(constants, md)


def fmi3_outputs(names, md):
    """The FMI 3.0 outputs to record for the FMI 2.0 names `names`."""
    arrays = array_starts(md)
    out = []
    for name in names:
        m = INDEXED.match(name)
        base = m.group(1) if m and m.group(1) in arrays else name
        if base not in out:
            out.append(base)
    return out


def as_fmi2(result, names, md):
    """An FMI 3.0 result with its array columns split back into the FMI 2.0 names."""
    arrays = array_starts(md)
    columns = {"time": result["time"]}
    for name in names:
        m = INDEXED.match(name)
        if m and m.group(1) in arrays:
            columns[name] = result[m.group(1)][:, int(m.group(2)) - 1]
        else:
            columns[name] = result[name]
    out = np.zeros(len(result), dtype=[(n, np.asarray(c).dtype) for n, c in columns.items()])
    for n, c in columns.items():
        out[n] = c
    return out


def simulate(fmu, md, scenario, variant, hold_constants=False):
    """One run (either FMI variant); returns the fmpy result, under the FMI 2.0 names, and the
    wall time. The FMI 3.0 variant always gets its constant inputs as start values;
    `hold_constants` does the same for the FMI 2.0 one (fmpy's table inputs and start values
    differ in the last bits, which saturated runs amplify: 4e-13 m after 51 s, 7e-5 m after
    60 s of the hard scenario)."""
    items = enum_items(md)
    allocator, extra = VARIANTS[variant]
    start_values = {
        "allocator": items["allocator"][allocator],
        "compensation": items["compensation"][scenario["compensation"]],
        "fault_knowledge": items["fault_knowledge"][scenario["knowledge"]],
        **scenario.get("params", {}),
        **extra,
    }
    table = input_table(scenario["phases"], scenario["stop"], scenario["target"], scenario["wind"])
    outputs = OUTPUTS
    if is_fmi3(md):
        table, constants = fmi3_inputs(table, md)
        start_values = {**constants, **fmi3_start_values(start_values, md)}
        outputs = fmi3_outputs(OUTPUTS, md)
    elif hold_constants:
        table, constants = held_constants(table, lambda n: INDEXED.match(n) is not None
                                          and not n.startswith("fault.stuck"))
        start_values = {**constants, **start_values}
    wall = time.perf_counter()
    result = fmpy.simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=scenario["stop"],
        output_interval=0.01,
        start_values=start_values,
        input=table,
        output=outputs,
        model_description=md,
    )
    wall = time.perf_counter() - wall
    return (as_fmi2(result, OUTPUTS, md) if is_fmi3(md) else result), wall


def metrics(result, scenario):
    t = result["time"]
    target = np.array(scenario["target"])
    pos = np.stack([result["x"], result["y"], result["z"]], axis=1)
    err = np.linalg.norm(pos - target[:3], axis=1)
    yaw = np.degrees(np.angle(np.exp(1j * (result["psi"] - target[3]))))
    dt = np.diff(t, prepend=t[0])
    threshold = 0.02 * np.linalg.norm(target[:3])
    outside = np.nonzero(err > threshold)[0]
    f_cmd = np.stack([result[f"f_cmd[{i}]"] for i in IDX], axis=1)
    at_limit = np.any(f_cmd >= F_MAX * (1.0 - 1e-6), axis=1)
    settled = t[outside[-1]] if len(outside) else 0.0
    mu_cmd = np.stack([result[f"mu_cmd[{i}]"] for i in IDX], axis=1)
    turn = np.abs(np.angle(np.exp(1j * np.diff(mu_cmd, axis=0))))
    # The servos' actual angles: how far they travelled, and how long some servo ran at its
    # rate limit (moved at least 99 % of mu_rate_max over an output interval).
    mu = np.stack([result[f"mu[{i}]"] for i in IDX], axis=1)
    moved = np.abs(np.angle(np.exp(1j * np.diff(mu, axis=0))))
    rate = scenario.get("params", {}).get("mu_rate_max", math.inf)
    at_rate = np.any(moved >= 0.99 * rate * np.diff(t)[:, None], axis=1)
    return dict(
        rms_position_m=float(np.sqrt(np.mean(err**2))),
        rms_yaw_deg=float(np.sqrt(np.mean(yaw**2))),
        final_position_m=float(err[-1]),
        peak_force_error_N=float(np.max(result["alloc_error"])),
        time_saturated_s=float(np.sum(dt[at_limit])),
        settling_time_s=float(settled),
        max_f_cmd_N=float(max(np.max(result[f"f_cmd[{i}]"]) for i in IDX)),
        angle_reversals=int(np.sum(turn > math.pi / 2)),
        servo_travel_rad_s=float(np.sum(turn) / (t[-1] - t[0])),
        actual_travel_rad_s=float(np.sum(moved) / (t[-1] - t[0])),
        time_at_rate_limit_s=float(np.sum(np.diff(t)[at_rate])),
        mu_rate_max=f"{rate:g}",
    )


def finish(fig, axes, title, path):
    """The common end of every figure: time axis, title, saved and closed."""
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def true_losses(phases, t):
    """The efficiency losses of the schedule at the times t."""
    out = np.zeros((len(t), N))
    for start, _df, _dmu, extra in phases:
        out[t >= start] = [extra.get(f"fault.e[{i}]", 0.0) for i in IDX]
    return out


def plot_identification(result, scenario, title, path):
    """Estimates against the truth: thrust offsets, efficiency losses, wind."""
    t = result["time"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    offsets = true_offsets(scenario["phases"], t)
    losses = true_losses(scenario["phases"], t)
    for i in IDX:
        (line,) = axes[0].plot(t, result[f"d_hat[{i}]"], label=f"d_hat[{i}]")
        axes[0].plot(t, offsets[:, i - 1], "--", color=line.get_color())
        (line,) = axes[1].plot(t, result[f"e_hat[{i}]"], label=f"e_hat[{i}]")
        axes[1].plot(t, losses[:, i - 1], "--", color=line.get_color())
    for k, axis in enumerate("xyz"):
        (line,) = axes[2].plot(t, result[f"wind_hat_{axis}"], label=f"wind_hat_{axis}")
        axes[2].plot(t, np.full_like(t, scenario["wind"][k]), "--", color=line.get_color())
    for ax, label in zip(axes, ["thrust offset (N)", "efficiency loss", "wind (m/s)"]):
        ax.set_ylabel(label)
        ax.grid(True)
        ax.legend(loc="upper right", fontsize=7, ncol=2)
    finish(fig, axes, title + " (dashed: truth)", path)


def plot_tracking(runs, scenario, path):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    labels = ["x (m)", "y (m)", "z (m, down)", "psi (rad)"]
    for ax, name, label, target in zip(axes, ["x", "y", "z", "psi"], labels, scenario["target"]):
        for alloc, (result, _) in runs.items():
            ax.plot(result["time"], result[name], label=alloc)
        ax.axhline(target, color="k", linestyle="--", linewidth=0.8, label="target")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best")
    finish(fig, axes, f"Fig. 9: tracking, {scenario['title']}", path)


def plot_per_propeller(result, series, ylabel, title, path, overlay=None):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for k, ax in enumerate(axes):
        i = k + 1
        for name_fmt, style, label in series:
            ax.plot(result["time"], result[name_fmt.format(i=i)], style, label=label, linewidth=1)
        if overlay is not None:
            ax.plot(result["time"], overlay[:, k], "k--", linewidth=1, label="true offset")
        ax.set_ylabel(f"{ylabel} {i}")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    finish(fig, axes, title, path)


def plot_fault_forces(result, title, path):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    names = ["dFx", "dFy", "dFz", "dMpsi"]
    units = ["N", "N", "N", "N m"]
    for j, ax in enumerate(axes):
        ax.plot(result["time"], result[f"D[{j + 1}]"], label=f"D{j + 1} (estimated)", linewidth=1)
        ax.plot(result["time"], result[names[j]], "k--", label=f"{names[j]} (true)", linewidth=1)
        ax.set_ylabel(units[j])
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    finish(fig, axes, title, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", required=True, help="path to AerostatFTC.fmu")
    parser.add_argument("--out", required=True, help="folder for plots and the summary")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    md = read_model_description(args.fmu)

    summary = []
    for scenario in scenarios():
        runs = {v: simulate(args.fmu, md, scenario, v) for v in VARIANTS}
        name = scenario["name"]
        prefix = name.replace("-", "_")
        plot_tracking(runs, scenario, out / f"{prefix}_fig09_tracking.png")
        for alloc, (result, wall) in runs.items():
            m = metrics(result, scenario)
            m.update(scenario=name, allocator=alloc, wall_s=wall, rtf=scenario["stop"] / wall)
            m.update(fault_knowledge=scenario["knowledge"])
            summary.append(m)
            if scenario.get("identification") and alloc == "qp":
                plot_identification(
                    result,
                    scenario,
                    f"Identification in wind ({name}, {alloc})",
                    out / f"{prefix}_identification_{alloc}.png",
                )
            if scenario.get("angle_figure") and alloc in ("pinv", "qp"):
                plot_per_propeller(
                    result,
                    [("mu_cmd[{i}]", "-", "commanded mu_cmd"), ("mu[{i}]", "-", "actual mu")],
                    "angle (rad)",
                    f"Angle commands against the servos' actual angles ({name}, {alloc})",
                    out / f"{prefix}_angle_{alloc}.png",
                )
            if not scenario["figures"] or alloc not in ("pinv", "qp"):
                continue
            offsets = true_offsets(scenario["phases"], result["time"])
            plot_per_propeller(
                result,
                [("f_cmd[{i}]", "-", "commanded f_cmd"), ("f[{i}]", "-", "actual f")],
                "thrust (N)",
                f"Fig. 10: thrust commands and actual thrust ({name}, {alloc})",
                out / f"{prefix}_fig10_thrust_{alloc}.png",
            )
            plot_per_propeller(
                result,
                [("mu_cmd[{i}]", "-", "commanded mu_cmd"), ("mu[{i}]", "-", "actual mu")],
                "angle (rad)",
                f"Fig. 11: vectoring angle commands and actual angles ({name}, {alloc})",
                out / f"{prefix}_fig11_angle_{alloc}.png",
            )
            plot_per_propeller(
                result,
                [("d_hat[{i}]", "-", "estimate d_hat")],
                "offset (N)",
                f"Fig. 12: thrust offset estimates against the true offsets ({name}, {alloc})",
                out / f"{prefix}_fig12_offsets_{alloc}.png",
                overlay=offsets,
            )
            plot_fault_forces(
                result,
                f"Fig. 13: estimated against true fault forces ({name}, {alloc})",
                out / f"{prefix}_fig13_fault_forces_{alloc}.png",
            )

    columns = [
        ("scenario", "scenario", "{}"),
        ("allocator", "allocator", "{}"),
        ("fault_knowledge", "faults", "{}"),
        ("rms_position_m", "RMS position error (m)", "{:.3f}"),
        ("rms_yaw_deg", "RMS yaw error (deg)", "{:.3f}"),
        ("final_position_m", "final position error (m)", "{:.4f}"),
        ("peak_force_error_N", "peak alloc_error (N)", "{:.2f}"),
        ("time_saturated_s", "time at f_max (s)", "{:.2f}"),
        ("settling_time_s", "settling time (s)", "{:.1f}"),
        ("max_f_cmd_N", "max f_cmd (N)", "{:.2f}"),
        ("angle_reversals", "angle reversals", "{}"),
        ("servo_travel_rad_s", "servo travel (rad/s)", "{:.2f}"),
        ("actual_travel_rad_s", "actual servo travel (rad/s)", "{:.2f}"),
        ("mu_rate_max", "mu_rate_max (rad/s)", "{}"),
        ("time_at_rate_limit_s", "time at the rate limit (s)", "{:.1f}"),
    ]
    lines = [
        "| " + " | ".join(c[1] for c in columns) + " |",
        "|" + "---|" * len(columns),
    ]
    for m in summary:
        lines.append("| " + " | ".join(fmt.format(m[key]) for key, _, fmt in columns) + " |")
    table = "\n".join(lines)
    notes = "\n".join(
        f"- {s['name']}: {s['title']} (compensation `{s['compensation']}`, "
        f"fault_knowledge `{s['knowledge']}`)"
        for s in scenarios()
    )
    (out / "summary.md").write_text(
        "# pinv against qp: saturation study (AerostatFTC.fmu in fmpy)\n\n"
        + notes
        + "\n\nSettling time: last time the position error exceeded 2 % of the initial distance. "
        + "Peak alloc_error: the W-weighted norm of achieved minus demanded force. "
        + "Time at f_max: how long some thrust command sat at 20 N. "
        + "Angle reversals: angle commands that turned by more than 90 degrees in one sample "
        + "(all propellers); servo travel: the angle swept by the commands per second; actual "
        + "servo travel: the same for the actual angles mu; time at the rate limit: how long "
        + "some servo turned at 99 % or more of mu_rate_max (inf: the paper's instant servo).\n\n"
        + table
        + "\n"
    )
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(table)
    print(f"wrote plots and summary to {out}")


if __name__ == "__main__":
    main()
