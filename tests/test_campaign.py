"""The fault-campaign runner (`campaign/`): a campaign run through a Dask cluster (a
scheduler and two worker processes on 127.0.0.1, started with `dask scheduler` and `dask
worker`, the current names of `dask-scheduler` and `dask-worker`; `--scheduler`) gives the same
rows as the same campaign on a local cluster, row for row, since a run is a function of its
seed; a campaign killed half-way and restarted has every run in its results file exactly once;
bad input (a scheduler that does not answer, N <= 0, an unknown configuration, variable or
Enumeration item) is refused with a clear message before anything runs, and a run that raises
is recorded with its error and seed while the campaign goes on. The metrics, the held rule and
the statistics are checked against numbers worked out by hand, and one run against physics:
with no fault and no compensation a steady wind leaves the position loop (no integral action)
offset downwind by drag / (M kp).

Runs here are short (10-30 simulated seconds) to keep the file near a minute of wall time.
"""

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from campaign import configurations, results, scenarios, summary, worker  # noqa: E402
from campaign.results import TIMING  # noqa: E402
from conftest import _env_path  # noqa: E402

PYTHON = sys.executable
BIN = Path(PYTHON).parent


@pytest.fixture(scope="session")
def ftc_fmu() -> str:
    return str(_env_path("FMU_DIR") / "AerostatFTC.fmu")


def campaign(*args, fmu, timeout=120, **kw):
    """Runs `python -m campaign` from the repository root; returns the CompletedProcess."""
    return subprocess.run([PYTHON, "-m", "campaign", "--fmu", fmu, "--quiet", *map(str, args)],
                          cwd=ROOT, capture_output=True, text=True, timeout=timeout, **kw)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def comparable(rows):
    """Rows by (scenario, configuration) without the fields that say where and how fast a run
    ran."""
    return {results.key(r): {k: v for k, v in r.items() if k not in TIMING} for r in rows}


def read_rows(out):
    return results.read(Path(out) / "results.jsonl")


# ---------------------------------------------------------------------------------------------
# Cluster against local


def test_cluster_campaign_equals_local_campaign_row_for_row(ftc_fmu, tmp_path):
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    # The workers run in an empty folder with no PYTHONPATH: they can import neither this
    # repository nor find the FMU by path, so the run code and the FMU must be shipped.
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "FMU_DIR")}
    cwd = tmp_path / "workers"
    cwd.mkdir()
    procs = [subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port",
                               str(port), "--no-dashboard"], cwd=cwd, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        for _ in range(2):
            procs.append(subprocess.Popen(
                [str(BIN / "dask"), "worker", address, "--nthreads", "1", "--no-nanny",
                 "--no-dashboard", "--local-directory", str(cwd)],
                cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        cluster = campaign(6, "--duration", 30, "--seed", 7, "--scheduler", address,
                           "--out", tmp_path / "cluster", "--no-summary", fmu=ftc_fmu)
        assert cluster.returncode == 0, cluster.stderr
    finally:
        # Workers first (a worker whose scheduler is gone keeps trying to reconnect).
        for p in reversed(procs):
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)
    local = campaign(6, "--duration", 30, "--seed", 7, "--out", tmp_path / "local",
                     "--no-summary", fmu=ftc_fmu)
    assert local.returncode == 0, local.stderr

    on_cluster, on_local = read_rows(tmp_path / "cluster"), read_rows(tmp_path / "local")
    names = configurations.load()["default"]
    assert len(on_cluster) == len(on_local) == 6 * len(names)
    assert set(comparable(on_cluster)) == {(k, n) for k in range(6) for n in names}
    assert comparable(on_cluster) == comparable(on_local)
    assert all(r["error"] is None for r in on_cluster), [r["error"] for r in on_cluster]
    # Every run ran on one of the two dask-worker processes, not in the client.
    worker_pids = {p.pid for p in procs[1:]}
    assert {int(r["worker"].rsplit(":", 1)[1]) for r in on_cluster} <= worker_pids
    # Each row's scenario is redrawn from the seed it records alone.
    for r in on_cluster:
        assert r["seed"] == scenarios.scenario_seed(7, r["scenario"])
        assert scenarios.draw(r["seed"])["start_values"] == r["scenario_values"]


# ---------------------------------------------------------------------------------------------
# Resume


def test_killed_campaign_resumes_with_every_run_exactly_once(ftc_fmu, tmp_path):
    out = tmp_path / "resume"
    args = [PYTHON, "-m", "campaign", "12", "--duration", "20", "--seed", "3", "--config",
            "pinv-force", "--config", "qp-force", "--out", str(out), "--no-summary", "--quiet",
            "--fmu", ftc_fmu]
    expected = {(k, n) for k in range(12) for n in ("pinv-force", "qp-force")}
    path = out / "results.jsonl"
    first = subprocess.Popen(args, cwd=ROOT, start_new_session=True,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and first.poll() is None:
            if path.exists() and path.read_bytes().count(b"\n") >= 4:
                break
            time.sleep(0.02)
    finally:
        # The whole session: the client and its local cluster's worker processes.
        os.killpg(first.pid, signal.SIGKILL)
        first.wait(timeout=20)
    before = results.read(path)
    assert 4 <= len(before) < len(expected), f"not killed half-way: {len(before)} rows"

    second = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert second.returncode == 0, second.stderr
    assert f"{len(before)} already in" in second.stderr
    after = results.read(path)
    keys = [results.key(r) for r in after]
    assert len(keys) == len(set(keys)) == len(expected)
    assert set(keys) == expected
    # The rows from before the kill are kept as they were, not redone.
    assert after[: len(before)] == before


def test_a_torn_last_row_is_dropped_and_appending_goes_on(tmp_path):
    path = tmp_path / "results.jsonl"
    rows = [dict(scenario=0, configuration="a", x=1.5), dict(scenario=1, configuration="a", x=2)]
    with results.Appender(path) as a:
        for r in rows:
            a.append(r)
    whole = path.read_bytes()
    path.write_bytes(whole + b'{"scenario": 2, "configu')  # a kill in the middle of a write
    assert results.read(path) == rows
    assert results.repair(path) == len(b'{"scenario": 2, "configu')
    assert path.read_bytes() == whole
    with results.Appender(path) as a:
        a.append(dict(scenario=2, configuration="a", x=3))
    assert [r["scenario"] for r in results.read(path)] == [0, 1, 2]


# ---------------------------------------------------------------------------------------------
# Bad input


def test_a_scheduler_that_does_not_answer_fails_within_10_s(ftc_fmu, tmp_path):
    port = free_port()  # nothing listens there once the probe socket is closed
    t0 = time.monotonic()
    r = campaign(2, "--duration", 10, "--scheduler", f"tcp://127.0.0.1:{port}", "--out",
                 tmp_path, fmu=ftc_fmu, timeout=30)
    elapsed = time.monotonic() - t0
    assert r.returncode == 2
    assert f"no Dask scheduler answers at tcp://127.0.0.1:{port}" in r.stderr, r.stderr
    assert elapsed < 10.0, f"took {elapsed:.1f} s"
    assert not (tmp_path / "results.jsonl").exists()


@pytest.mark.parametrize("n", ["0", "-3"])
def test_nonpositive_n_is_refused_before_anything_runs(ftc_fmu, tmp_path, n):
    r = campaign(n, "--out", tmp_path / "out", fmu=ftc_fmu, timeout=30)
    assert r.returncode == 2
    assert f"N must be at least 1 scenario, not {int(n)}" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_an_unknown_configuration_is_refused_before_anything_runs(ftc_fmu, tmp_path):
    r = campaign(2, "--config", "qp-force", "--config", "qp-turbo", "--out", tmp_path / "out",
                 fmu=ftc_fmu, timeout=30)
    assert r.returncode == 2
    assert "unknown configuration 'qp-turbo'" in r.stderr and "qp-actuator" in r.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("values, message", [
    ({"allocator": "qp", "w_alloc[9]": 1.0}, "variable 'w_alloc[9]' is not in the model"),
    ({"allocator": 2}, "variable 'allocator': 2 is not an item of AllocatorMode (give one of pinv, qp by name)"),
    ({"allocator": "lsq"}, "variable 'allocator': 'lsq' is not an item of AllocatorMode"),
    ({"fault.df[1]": 3.0}, "variable 'fault.df[1]' is set by every scenario"),
    ({"x": 3.0}, "variable 'x' cannot be set (causality output"),
    ({"w_alloc[4]": "ten"}, "variable 'w_alloc[4]' is a Real: 'ten' is not a number"),
])
def test_a_bad_configuration_is_refused_naming_the_variable(ftc_fmu, tmp_path, values, message):
    path = tmp_path / "configurations.json"
    path.write_text(json.dumps({"configurations": {"mine": {"start_values": values}}}))
    r = campaign(2, "--configurations", path, "--config", "mine", "--out", tmp_path / "out",
                 fmu=ftc_fmu, timeout=30)
    assert r.returncode == 2
    assert f"configuration 'mine': {message}" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


def test_a_run_that_raises_is_recorded_with_its_error_and_the_campaign_goes_on(ftc_fmu, tmp_path):
    # A negative internal step passes the configuration's type check (a Real) but the FMU
    # refuses it when it is set, so every run of "broken" raises inside fmpy.
    path = tmp_path / "configurations.json"
    path.write_text(json.dumps({"configurations": {
        "pinv-force": {"start_values": {"allocator": "pinv", "compensation": "force"}},
        "broken": {"start_values": {"allocator": "pinv", "h_int": -1.0}},
    }}))
    r = campaign(2, "--duration", 10, "--configurations", path, "--config", "pinv-force",
                 "--config", "broken", "--serial", "--out", tmp_path / "out", fmu=ftc_fmu)
    assert r.returncode == 0, r.stderr
    rows = {results.key(x): x for x in read_rows(tmp_path / "out")}
    assert len(rows) == 4
    for k in range(2):
        bad, good = rows[(k, "broken")], rows[(k, "pinv-force")]
        assert "h_int" in bad["error"] and bad["seed"] == scenarios.scenario_seed(2022, k)
        assert bad["held"] is None and bad["rms_position_m"] is None
        assert good["error"] is None and good["rms_position_m"] > 0
    assert "2 failed" in r.stderr
    summary_md = (tmp_path / "out" / "summary.md").read_text()
    assert "| broken | 2 | 2 | 0 | - |" in summary_md


# ---------------------------------------------------------------------------------------------
# One run against physics


def test_steady_wind_offset_is_the_drag_over_the_position_gain(ftc_fmu, tmp_path):
    # No fault, start at the target, wind 2 m/s along +x, compensation none (the allocator
    # realises the PID force U alone) and pinv (unsaturated: the drag is 11 N). At rest the
    # airspeed is -wind, so the hull drag 1/2 rho cd_h A_h v^2 pushes along +x and the PID's
    # proportional term balances it (ki = 0 for x): (m + m11) kp e = drag, eq (22)-(23):
    # e = 0.5 * 1.225 * 0.3 * 14.8838 * 4 / ((72 + 10.8147) * 0.1) = 1.3209 m downwind.
    md_items = configurations.enum_items(
        __import__("fmpy").read_model_description(ftc_fmu))
    drag = 0.5 * 1.225 * 0.3 * 14.883797851206218 * 2.0**2
    offset = drag / ((72.0 + 10.8147) * 0.1)
    values = {n: 0.0 for n in scenarios.SCENARIO_VARIABLES}
    values.update({f"fault.stuck[{i}]": False for i in range(1, 5)})
    # Told the (absent) faults: the paper's observer, no wind estimate fed forward, so the PID
    # alone meets the drag.
    values.update(z0=20.0, z_c=20.0, wind_x=2.0, allocator=md_items["allocator"]["pinv"],
                  compensation=md_items["compensation"]["none"],
                  fault_knowledge=md_items["fault_knowledge"]["told"])
    spec = dict(row=dict(scenario=0), start_values=values, target=(0.0, 0.0, 20.0, 0.0),
                duration_s=120.0, output_interval_s=0.01,
                hold=dict(radius_m=offset - 0.05, settled_fraction=0.4, window_s=10.0),
                f_max=20.0)
    blob = worker_blob(ftc_fmu)
    row = worker.run_spec(spec, blob, root=str(tmp_path))
    assert row["error"] is None, row["error"]
    # The slow closed-loop pole s^2 + kd s + kp = 0 is at -0.113 1/s (drag adds damping), so
    # after 120 s the transient is below 1e-5 of the offset.
    assert row["final_position_m"] == pytest.approx(offset, rel=1e-3)
    # The radius is set 5 cm inside the offset: the settled interval is above it throughout.
    assert row["held"] is False and row["settled_windows_above"] == 5
    assert row["angle_reversals"] == 0


def worker_blob(path):
    import hashlib

    data = Path(path).read_bytes()
    return hashlib.sha256(data).hexdigest(), data


# ---------------------------------------------------------------------------------------------
# Metrics and statistics, by hand


def constructed_result():
    """10 s at 0.01 s: the error along x is 8 m until 4 s, then 1 m; the yaw error 0.1 rad;
    propeller 1's angle command flips by pi every sample from 5 s (after a first command of
    0.5 rad), the others hold 0; `saturated` for the first 2 s; f_cmd[2] at 20 N for 3 s."""
    t = np.round(np.arange(0, 1001) * 0.01, 10)
    n = len(t)
    res = {"time": t, "x": np.where(t < 4.0, 8.0, 1.0), "y": np.zeros(n), "z": np.zeros(n),
           "psi": np.full(n, 0.1), "alloc_error": np.where(t < 1.0, 30.0, 0.5),
           "saturated": t < 2.0 - 1e-9, "alloc_status": np.where(t == 0, -1, 3)}
    for i in range(1, 5):
        res[f"f_cmd[{i}]"] = np.zeros(n)
        res[f"mu_cmd[{i}]"] = np.zeros(n)
    res["f_cmd[2]"] = np.where(t < 3.0 - 1e-9, 20.0, 5.0)
    mu = np.full(n, 0.5)
    flips = t >= 5.0 - 1e-9
    mu[flips] = np.where(np.arange(flips.sum()) % 2 == 0, 0.5 - math.pi, 0.5)
    mu[0] = 0.0
    res["mu_cmd[1]"] = mu
    return res


def test_metrics_of_a_constructed_run():
    res = constructed_result()
    hold = dict(radius_m=2.0, settled_fraction=0.4, window_s=1.0)
    m = worker.metrics(res, (0.0, 0.0, 0.0, 0.0), hold, 20.0)
    # 400 samples (t < 4) at 8 m and 601 at 1 m: RMS = sqrt((400 * 64 + 601) / 1001).
    assert m["rms_position_m"] == pytest.approx(math.sqrt((400 * 64 + 601) / 1001))
    assert m["final_position_m"] == 1.0
    assert m["rms_yaw_deg"] == pytest.approx(math.degrees(0.1))
    # Each row counts its step to the previous row (dt = 0.01 s): rows 1..199 saturated.
    assert m["time_saturated_s"] == pytest.approx(1.99)
    assert m["time_at_f_max_s"] == pytest.approx(2.99)
    assert m["peak_alloc_error_N"] == 30.0
    # From the first sample (t = 0.01) on: rows 500..1000 (t >= 5 s) alternate with row 499
    # before them, so the 501 steps 499->500 ... 999->1000 each turn by pi; the first command
    # (0 -> 0.5 rad at t = 0.01, before any sample) is not counted. Travel: 501 pi over 10 s.
    assert m["angle_reversals"] == 501
    assert m["servo_travel_rad_s"] == pytest.approx(501 * math.pi / 10.0)
    assert m["time_to_hold_s"] == pytest.approx(3.99)
    # Settled interval: from 6 s; error 1 m < 2 m throughout.
    assert m["settled_max_m"] == 1.0 and m["settled_windows_above"] == 0 and m["held"] is True
    assert m["fallback_samples"] == 0


def test_held_needs_every_settled_window_within_the_radius():
    res = constructed_result()
    x = res["x"].copy()
    x[(res["time"] > 7.25) & (res["time"] < 7.5)] = 3.0  # 3 m inside the window [7, 8) s
    res["x"] = x
    m = worker.metrics(res, (0.0, 0.0, 0.0, 0.0),
                       dict(radius_m=2.0, settled_fraction=0.4, window_s=1.0), 20.0)
    assert m["final_position_m"] == 1.0 and m["settled_windows_above"] == 1 and m["held"] is False
    # An excursion before the settled interval (from 6 s) does not count.
    res = constructed_result()
    x = res["x"].copy()
    x[(res["time"] > 5.0) & (res["time"] < 5.9)] = 3.0
    res["x"] = x
    m = worker.metrics(res, (0.0, 0.0, 0.0, 0.0),
                       dict(radius_m=2.0, settled_fraction=0.4, window_s=1.0), 20.0)
    assert m["held"] is True


def test_wilson_interval_and_sign_test_by_hand():
    # Wilson, 8 of 10, z = 1.96: centre (0.8 + 1.9208 / 10) / 1.38416 = 0.71673, half width
    # 1.96 / 1.38416 * sqrt(0.016 + 0.0096040) = 0.22657.
    low, high = summary.wilson(8, 10)
    assert low == pytest.approx(0.71673 - 0.22657, abs=1e-4)
    assert high == pytest.approx(0.71673 + 0.22657, abs=1e-4)
    assert summary.wilson(0, 0) == (0.0, 1.0)
    # The interval contains k / n, at the ends too: (0, 7) put its low end 1e-17 above 0 and
    # (10, 10) its high end below 1 before the clamp, a negative error bar in the plots.
    for n in range(1, 400):
        for k in (0, n // 3, n):
            low, high = summary.wilson(k, n)
            assert 0.0 <= low <= k / n <= high <= 1.0, (k, n, low, high)
    # Sign test: 1 against 9: 2 (C(10,0) + C(10,1)) / 2^10 = 22 / 1024; 5 : 5 -> 1.
    assert summary.sign_test(1, 9) == pytest.approx(22 / 1024)
    assert summary.sign_test(9, 1) == pytest.approx(22 / 1024)
    assert summary.sign_test(5, 5) == 1.0


def test_paired_configurations_differ_only_in_the_allocator(ftc_fmu):
    md = __import__("fmpy").read_model_description(ftc_fmu)
    loaded = configurations.load()
    names = ["pinv-force", "qp-force", "pinv-actuator", "qp-actuator", "qp-actuator-yaw-priority"]
    resolved = configurations.resolve_all(loaded, names, md)
    assert configurations.pairs(resolved, md) == [("qp-force", "pinv-force"),
                                                  ("qp-actuator", "pinv-actuator")]


def test_the_local_cluster_runs_without_the_profiler_and_with_slow_timers():
    # The profiler's per-second history grew every worker's memory with every run (README,
    # Scheduling); the setting must reach the worker processes, not only the client, and the
    # slower ticks and monitors (schedule.LOCAL_WORKER_CONFIG, in ms here) the servers that
    # were started with it: the scheduler (in this process, without work stealing) and the
    # workers. The client's own configuration is left as it was.
    import dask
    from campaign import schedule

    def scheduler_timers(dask_scheduler):
        pcs = dask_scheduler.periodic_callbacks
        return (pcs["tick"].callback_time, pcs["monitor"].callback_time,
                sorted(dask_scheduler.extensions))

    def worker_timers(dask_worker):
        import dask

        pcs = dask_worker.periodic_callbacks
        return (pcs["tick"].callback_time, pcs["monitor"].callback_time,
                pcs["memory_monitor"].callback_time,
                dask.config.get("distributed.worker.profile.enabled"))

    with schedule.client_for(None, 1) as client:
        tick, monitor, extensions = client.run_on_scheduler(scheduler_timers)
        workers = client.run(worker_timers)
    assert (tick, monitor) == (1000, 2000)
    assert "stealing" not in extensions
    assert list(workers.values()) == [(1000, 2000, 1000, False)]
    assert dask.config.get("distributed.worker.profile.enabled") is True
