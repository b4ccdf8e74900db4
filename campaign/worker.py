"""What runs on a worker: one closed-loop run of AerostatFTC.fmu and its metrics.

This module is shipped to the Dask workers by value (cloudpickle's `register_pickle_by_value`,
see `campaign.schedule`), so a worker needs the pinned Python packages (fmpy, numpy,
dask[distributed]) but neither this repository nor the FMU on its disk. It therefore imports
nothing from the rest of the package: every function a run needs is here.

A task is a plain dict (`run_spec`): the FMU's digest, the start values (scenario and
configuration merged, every Enumeration already resolved to its item number by the client), the
run's duration and the `held` rule. The result is one flat, JSON-ready row.
"""

import math
import os
import shutil
import tempfile
import time
import traceback
import zipfile

import numpy as np

N_PROPELLERS = 4
IDX = range(1, N_PROPELLERS + 1)

# The outputs a run records (everything the metrics need and nothing more: fmpy's recording
# per step is a large part of a run's cost).
OUTPUTS = (
    ["x", "y", "z", "psi", "alloc_error", "saturated", "alloc_status"]
    + [f"f_cmd[{i}]" for i in IDX]
    + [f"mu_cmd[{i}]" for i in IDX]
)

# Metric names of a row, in table order (None in a row whose run failed).
METRICS = (
    "rms_position_m",
    "final_position_m",
    "settled_max_m",
    "rms_yaw_deg",
    "time_saturated_s",
    "time_at_f_max_s",
    "peak_alloc_error_N",
    "angle_reversals",
    "servo_travel_rad_s",
    "fallback_samples",
    "time_to_hold_s",
)


def extracted_fmu(blob, root):
    """The FMU of `blob` = (sha256 hex, bytes) extracted under `root`, once per directory.

    The folder is named by the digest and made by extracting into a temporary sibling and
    renaming it, so concurrent workers sharing `root` never see a half-written FMU, and every
    run of a worker loads the shared library from the same path (a new path per run would map
    a new copy of the library each time).
    """
    sha, data = blob
    target = os.path.join(root, f"aerostat-fmu-{sha[:16]}")
    if os.path.isfile(os.path.join(target, "modelDescription.xml")):
        return target
    os.makedirs(root, exist_ok=True)
    staging = tempfile.mkdtemp(prefix="aerostat-fmu-", dir=root)
    path = os.path.join(staging, "model.fmu")
    with open(path, "wb") as f:
        f.write(data)
    unpacked = os.path.join(staging, "unpacked")
    with zipfile.ZipFile(path) as z:
        z.extractall(unpacked)
    try:
        os.rename(unpacked, target)
    except OSError:
        # Another process won the race; its copy is complete (rename is atomic).
        if not os.path.isfile(os.path.join(target, "modelDescription.xml")):
            raise
    shutil.rmtree(staging, ignore_errors=True)
    return target


def unzip_root():
    """Where a worker keeps its extracted FMU: the Dask worker's own local directory (removed
    with the worker), or the system temporary folder outside Dask (the serial baseline)."""
    try:
        from distributed import get_worker

        return get_worker().local_directory
    except (ImportError, ValueError):
        return tempfile.gettempdir()


class RunLog:
    """The FMU logger of this process's runs: keeps the messages of fmi2Warning and worse (the
    FMU names the refused variable and value) of the run in progress; outside a run (another
    FMU instance of the process, which fmpy's proxy sends here too) it prints them."""

    def __init__(self):
        self.messages = None

    def start(self):
        self.messages = []
        return self.messages

    def stop(self):
        self.messages = None

    def __call__(self, _component, _instance, status, _category, message):
        if status >= 1:
            text = message.decode("utf-8", "replace")
            if self.messages is not None:
                self.messages.append(text)
            else:
                print(text)


_LOG = RunLog()
# The callbacks of the last instance (see `simulate`).
_CALLBACKS = None


def simulate(unzipdir, start_values, duration, output_interval):
    """One run through fmpy; the FMU instance is freed whatever happens, and an error carries
    the FMU's own log messages.

    `fmpy.simulate_fmu` frees the instance it creates only when the simulation returns, so a
    run that raises would leak an instance (and keep its library loaded); instantiating here
    and freeing in `finally` makes every run end with fmi2FreeInstance and the library's
    unload.
    """
    import fmpy
    from fmpy.model_description import read_model_description

    global _CALLBACKS
    md = read_model_description(unzipdir, validate=False)
    messages = _LOG.start()
    fmu = fmpy.instantiate_fmu(unzipdir, md, fmi_type="CoSimulation", logger=_LOG)
    # fmpy routes every FMI 2.0 logger through one native proxy that remembers only the last
    # Python logger handed to it (fmpy.logging.addLoggerProxy): keep that one alive, or the
    # next instance of this process that logs calls freed memory.
    _CALLBACKS = fmu.callbacks
    try:
        return fmpy.simulate_fmu(
            unzipdir,
            validate=False,
            start_time=0.0,
            stop_time=duration,
            output_interval=output_interval,
            start_values=start_values,
            output=OUTPUTS,
            model_description=md,
            fmu_instance=fmu,
            fmi_type="CoSimulation",
        )
    except Exception as e:
        if messages:
            raise RuntimeError(f"{e} FMU: {' | '.join(messages)}") from e
        raise
    finally:
        fmu.freeInstance()
        _LOG.stop()


def wrap(angle):
    """Angle wrapped into (-pi, pi]."""
    return np.angle(np.exp(1j * angle))


def metrics(result, target, hold, f_max):
    """Per-run metrics from the recorded outputs (documented in campaign/README.md).

    `target` is (x_c, y_c, z_c, psi_c); `hold` is the held rule: `radius_m` (the position error
    bound), `settled_fraction` (the settled interval is the last fraction of the run) and
    `window_s` (its windows); `f_max` the thrust limit of the run. Angle reversals and servo travel count from the first controller
    sample on (the row at t = 0 holds no command yet, alloc_status = -1).
    """
    t = np.asarray(result["time"], dtype=float)
    duration = t[-1] - t[0]
    pos = np.stack([result["x"], result["y"], result["z"]], axis=1)
    err = np.linalg.norm(pos - np.asarray(target[:3]), axis=1)
    yaw = np.degrees(wrap(np.asarray(result["psi"]) - target[3]))
    dt = np.diff(t, prepend=t[0])
    f_cmd = np.stack([result[f"f_cmd[{i}]"] for i in IDX], axis=1)
    at_limit = np.any(f_cmd >= f_max * (1.0 - 1e-9), axis=1)
    saturated = np.asarray(result["saturated"], dtype=bool)
    status = np.asarray(result["alloc_status"])
    sampled = np.nonzero(status >= 0)[0]
    first = sampled[0] if len(sampled) else len(t)
    mu_cmd = np.stack([result[f"mu_cmd[{i}]"] for i in IDX], axis=1)[first:]
    turn = np.abs(wrap(np.diff(mu_cmd, axis=0)))

    radius = hold["radius_m"]
    settled_from = t[-1] - hold["settled_fraction"] * duration
    settled = t >= settled_from - 1e-9
    # Windows of window_s from the settled interval's start; a window "above" holds an error
    # beyond the radius at some recorded time.
    window = np.floor((t[settled] - settled_from) / hold["window_s"] + 1e-9).astype(int)
    above = np.unique(window[err[settled] > radius])
    outside = np.nonzero(err > radius)[0]
    final = float(err[-1])
    return dict(
        rms_position_m=float(np.sqrt(np.mean(err**2))),
        final_position_m=final,
        settled_max_m=float(np.max(err[settled])),
        rms_yaw_deg=float(np.sqrt(np.mean(yaw**2))),
        time_saturated_s=float(np.sum(dt[saturated])),
        time_at_f_max_s=float(np.sum(dt[at_limit])),
        peak_alloc_error_N=float(np.max(result["alloc_error"])),
        angle_reversals=int(np.sum(turn > math.pi / 2)),
        servo_travel_rad_s=float(np.sum(turn) / duration),
        fallback_samples=int(np.sum(status == 2)),
        time_to_hold_s=float(t[outside[-1]] - t[0]) if len(outside) else 0.0,
        settled_windows_above=int(len(above)),
        held=bool(final <= radius and len(above) == 0),
    )


def run_spec(spec, blob, root=None):
    """Runs one task and returns its row; a run that raises gives a row with `error` set (the
    campaign goes on) and every metric None. `root` is where the FMU is extracted (default:
    `unzip_root()`)."""
    row = dict(spec["row"])
    wall = time.perf_counter()
    cpu = time.process_time()
    thread_cpu = time.thread_time()
    try:
        unzipdir = extracted_fmu(blob, root or unzip_root())
        result = simulate(unzipdir, spec["start_values"], spec["duration_s"], spec["output_interval_s"])
        row.update(metrics(result, spec["target"], spec["hold"], spec["f_max"]))
        row["error"] = None
    except Exception as e:  # noqa: BLE001: a failed run is a result, recorded with its error
        row.update({m: None for m in METRICS})
        row.update(settled_windows_above=None, held=None)
        row["error"] = f"{type(e).__name__}: {e}".strip() or traceback.format_exc(limit=1)
    row["wall_s"] = time.perf_counter() - wall
    row["cpu_s"] = time.process_time() - cpu
    row["thread_cpu_s"] = time.thread_time() - thread_cpu
    row["worker"] = f"{os.uname().nodename}:{os.getpid()}"
    return row


def rss_bytes():
    """Resident set size of this process (sampled on every worker by the memory log)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def pid_rss():
    """(process id, resident set size in bytes) of this worker."""
    return os.getpid(), rss_bytes()
