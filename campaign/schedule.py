"""Building the runs of a campaign and running them: on a Dask LocalCluster (default), on an
existing Dask cluster (`--scheduler`), or serially in this process (the baseline).

The FMU is shipped to the workers: the client reads it once, `Client.scatter(...,
broadcast=True)` puts its bytes (with their sha256) on every worker, and each worker extracts
it once into its own local directory (`campaign.worker.extracted_fmu`). A worker therefore
needs no shared file system and cannot run a different build than the one the client checked
the configurations against (the digest is recorded in every row). The code of a run is shipped
too, by value (`ByValue`), so the scheduler and the workers need only the pinned packages, not
this repository.
"""

import contextlib
import logging
import os
import tempfile
import time

import cloudpickle
import dask

from . import worker
from .results import key
from .scenarios import describe, draw, scenario_seed

# How long `--scheduler` waits for the scheduler to answer, and then for a worker (s): the
# issue's bad-input rule is a clear failure within 10 s, including Python's start, the imports
# and reading the FMU (2-3 s on the loaded 2-core machine, more under heavy load); a scheduler
# that is up answers a connection in milliseconds, even across a network.
SCHEDULER_TIMEOUT_S = 3.0
WORKER_WAIT_S = 30.0


class ScheduleError(RuntimeError):
    """A scheduler that does not answer or has no workers."""


def build_specs(*, campaign_seed, n_scenarios, names, resolved, duration_s, output_interval_s,
                hold, plant, fmu_sha256):
    """Every run of the campaign, scenario by scenario, in the order of `names`."""
    specs = []
    for k in range(n_scenarios):
        seed = scenario_seed(campaign_seed, k)
        scenario = draw(seed)
        columns = describe(scenario, plant)
        for name in names:
            values = dict(scenario["start_values"])
            values.update(resolved[name])
            row = dict(
                campaign_seed=campaign_seed,
                scenario=k,
                seed=seed,
                configuration=name,
                configuration_values=resolved[name],
                scenario_values=scenario["start_values"],
                duration_s=duration_s,
                output_interval_s=output_interval_s,
                fmu_sha256=fmu_sha256,
                **columns,
            )
            specs.append(
                dict(
                    row=row,
                    start_values=values,
                    target=scenario["target"],
                    duration_s=duration_s,
                    output_interval_s=output_interval_s,
                    hold=hold,
                    f_max=resolved[name].get("f_max", plant["f_max"]),
                )
            )
    return specs


def failed_row(spec, error):
    """The row of a run whose task itself failed (a worker that died, say)."""
    row = dict(spec["row"])
    row.update({m: None for m in worker.METRICS})
    row.update(settled_windows_above=None, held=None, wall_s=None, cpu_s=None, thread_cpu_s=None,
               worker=None)
    row["error"] = f"{type(error).__name__}: {error}"
    return row


def progress_bar(total, done, quiet):
    """tqdm bar: runs done of the campaign, runs per second and time left."""
    from tqdm import tqdm

    return tqdm(total=total, initial=done, unit="run", desc="campaign", disable=quiet,
                mininterval=1.0, smoothing=0.05, dynamic_ncols=True)


# The local cluster's workers run without Dask's statistical profiler. It samples the task
# thread's stack every 10 ms and keeps one call tree per second of wall time in a history of
# `distributed.admin.low-level-log-length` (1000) entries: a worker's memory grew with every
# run until 1000 s of history were full (docs/results.md, "Worker memory over 1000 runs"), and
# nothing here reads the profiles (there is no dashboard). Workers of an existing cluster keep
# their own configuration: start them with DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False
# for the same flat memory.
#
# The local cluster's servers also wake less often. The scheduler, the nannies (both in the
# client process) and the workers check their event loop every 20 ms (`admin.tick`), sample
# the memory every 100 ms and the system every 500 ms; on two cores every such wake-up is
# taken from a run. At 1 s, 1 s and 2 s the client process took 1.1 s of CPU per 100 runs
# instead of 1.4-2.1 s, and a worker's threads beside the run 0.4 s instead of 0.8-1.3 s
# (docs/results.md, "Fault campaign"); the memory limit is then enforced within a second
# instead of 0.1 s, and nothing here reads the tick's warnings. Work stealing is off: the
# scheduler queues the tasks (`worker-saturation`) and hands one to each worker that is free,
# so there is nothing to steal.
LOCAL_WORKER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.scheduler.work-stealing": False,
}


@contextlib.contextmanager
def client_for(scheduler, workers):
    """A Dask client: to the cluster at `scheduler`, or to a new LocalCluster of `workers`
    single-threaded worker processes (fmpy's stepping loop is Python and holds the GIL, so
    threads would not run in parallel)."""
    from distributed import Client, LocalCluster

    if scheduler is None:
        with dask.config.set(LOCAL_WORKER_CONFIG):
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=logging.ERROR)
        with cluster, Client(cluster) as client:
            yield client
        return
    try:
        client = Client(scheduler, timeout=SCHEDULER_TIMEOUT_S)
    except (OSError, TimeoutError) as e:
        raise ScheduleError(
            f"no Dask scheduler answers at {scheduler} within {SCHEDULER_TIMEOUT_S:.0f} s ({e}); "
            "start one (`dask scheduler`, then `dask worker ADDRESS`) or drop --scheduler to "
            "run on a local cluster"
        ) from None
    with client:
        try:
            client.wait_for_workers(1, timeout=WORKER_WAIT_S)
        except (TimeoutError, OSError):
            raise ScheduleError(
                f"the Dask scheduler at {scheduler} has no worker after {WORKER_WAIT_S:.0f} s; "
                f"start one with `dask worker {scheduler}`"
            ) from None
        yield client


class ByValue:
    """A function that pickles by value whatever pickler meets it.

    Dask pickles a task graph with plain pickle first, which stores a module-level function
    by reference (`campaign.worker.run_spec`), and the scheduler and the workers, which need
    not have this repository, then fail to import it. This wrapper pickles as a call of
    `cloudpickle.loads` on the function pickled by value, so what arrives is the function
    itself; `cloudpickle` is a dependency of Dask and importable wherever Dask runs.
    """

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, *args, **kwargs):
        return self.fn(*args, **kwargs)

    def __reduce__(self):
        cloudpickle.register_pickle_by_value(worker)
        return cloudpickle.loads, (cloudpickle.dumps(self.fn),)


def run_dask(client, specs, blob, on_row, *, bar, memory=None):
    """Submits one task per run and hands each finished row to `on_row`, in completion order.
    `memory(client, runs_done)` is called after every finished run (the memory log)."""
    from distributed import as_completed

    task = ByValue(worker.run_spec)
    shipped = client.scatter(blob, broadcast=True, hash=True)
    by_future = {}
    for spec in specs:
        run_key = "aerostat-run-{}-{}-{}-{}".format(
            spec["row"]["campaign_seed"], spec["row"]["scenario"], spec["row"]["configuration"],
            spec["row"]["fmu_sha256"][:12],
        )
        future = client.submit(task, spec, shipped, key=run_key, pure=False)
        by_future[future.key] = (future, spec)
    done = 0
    for future in as_completed([f for f, _ in by_future.values()]):
        _, spec = by_future.pop(future.key)
        try:
            row = future.result()
        except Exception as e:  # noqa: BLE001: a task that could not run is a recorded result
            row = failed_row(spec, e)
        future.release()
        on_row(row)
        done += 1
        bar.update(1)
        if memory is not None:
            memory(client, done)


def run_serial(specs, blob, on_row, *, bar, memory=None):
    """The same runs one after the other in this process (the baseline of the speed-up)."""
    with tempfile.TemporaryDirectory(prefix="aerostat-campaign-") as root:
        for done, spec in enumerate(specs, start=1):
            on_row(worker.run_spec(spec, blob, root=root))
            bar.update(1)
            if memory is not None:
                memory(None, done)


class MemoryLog:
    """Samples every worker's resident set size into a CSV file every `every` finished runs
    (columns: runs_done, elapsed_s, worker, pid, rss_bytes)."""

    def __init__(self, path, every):
        self.path = path
        self.every = every
        self.t0 = time.perf_counter()
        self._f = open(path, "a")
        if self._f.tell() == 0:
            self._f.write("runs_done,elapsed_s,worker,pid,rss_bytes\n")

    def __call__(self, client, runs_done):
        if runs_done % self.every and runs_done != 1:
            return
        if client is None:
            samples = {"serial": (os.getpid(), worker.rss_bytes())}
        else:
            samples = client.run(ByValue(worker.pid_rss))
        elapsed = time.perf_counter() - self.t0
        for name, (pid, rss) in sorted(samples.items()):
            self._f.write(f"{runs_done},{elapsed:.1f},{name},{pid},{rss}\n")
        self._f.flush()

    def close(self):
        self._f.close()


def pending(specs, rows):
    """The specs that have no row yet (resume)."""
    have = {key(r) for r in rows}
    return [s for s in specs if (s["row"]["scenario"], s["row"]["configuration"]) not in have]
