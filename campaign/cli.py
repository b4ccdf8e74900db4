"""`python -m campaign [N] [options]`: see campaign/README.md."""

import argparse
import contextlib
import hashlib
import os
import pathlib
import re
import sys
import time

from . import configurations, results, schedule, summary

ROOT = pathlib.Path(__file__).resolve().parent.parent

DEFAULT_SCENARIOS = 200
DEFAULT_SEED = 2022
# 200 s, the paper's scenario length: its loop settles in 70-80 s from 37 m away, the farthest
# start here is about 94 m away and the paper's 90 m scenario settles in 76-79 s, so the last
# 40 % (from 120 s) is settled for a healthy loop.
DEFAULT_DURATION_S = 200.0
# The controller's sample period Ts: every sample is recorded, so angle reversals per sample
# are counted.
OUTPUT_INTERVAL_S = 0.01
# Held rule. 5 m: the position loop has no integral action (ki = 0 for x, y, z), so a healthy
# loop in the strongest drawn wind, 3 m/s, sits F / (M kp) = 24.6 N / (82.8 kg * 0.1 1/s^2) =
# 3.0 m downwind; 5 m leaves 2 m above that. Windows of 10 s over the last 40 % of the run.
HOLD = dict(radius_m=5.0, settled_fraction=0.4, window_s=10.0)
SCHEDULER_RE = re.compile(r"^(tcp|tls|inproc|ucx|ws|wss)://[^\s/:]+(:\d+)?$")


class UsageError(ValueError):
    pass


def positive_int(text):
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"N must be a whole number of scenarios, not {text!r}")
    if n <= 0:
        raise argparse.ArgumentTypeError(f"N must be at least 1 scenario, not {n}")
    return n


def positive_float(text):
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not x > 0 or x != x or x == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} must be a positive finite number")
    return x


def parser():
    p = argparse.ArgumentParser(
        prog="python -m campaign",
        description="Fault campaign: N seeded fault scenarios through AerostatFTC.fmu for each "
        "configuration, on a Dask cluster; results appended to OUT/results.jsonl (resumable), "
        "summary and plots in OUT.",
    )
    p.add_argument("scenarios", nargs="?", type=positive_int, default=DEFAULT_SCENARIOS,
                   metavar="N", help=f"number of scenarios (default {DEFAULT_SCENARIOS})")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED,
                   help=f"campaign seed (default {DEFAULT_SEED})")
    p.add_argument("--config", action="append", default=[], metavar="NAME",
                   help="a configuration to run (repeatable; default: the file's 'default')")
    p.add_argument("--configurations", default=str(configurations.DEFAULT_FILE), metavar="FILE",
                   help="configurations file (default campaign/configurations.json)")
    p.add_argument("--fmu", default=None,
                   help="AerostatFTC.fmu (default $FMU_DIR/AerostatFTC.fmu, else "
                   "target/fmu/AerostatFTC.fmu)")
    p.add_argument("--duration", type=positive_float, default=DEFAULT_DURATION_S, metavar="S",
                   help=f"simulated seconds per run (default {DEFAULT_DURATION_S:g})")
    p.add_argument("--out", default=str(ROOT / "out" / "campaign"), metavar="DIR",
                   help="results, summary and plots (default out/campaign)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on the Dask cluster at ADDRESS (tcp://HOST:PORT)")
    where.add_argument("--serial", action="store_true",
                       help="run every run one after the other in this process (the baseline)")
    p.add_argument("--workers", type=positive_int, default=None, metavar="K",
                   help="local worker processes (default: every core)")
    p.add_argument("--fresh", action="store_true", help="delete OUT/results.jsonl first")
    p.add_argument("--results", default=None, metavar="FILE",
                   help="results file (default OUT/results.jsonl)")
    p.add_argument("--memory-log", default=None, metavar="CSV",
                   help="sample every worker's RSS into CSV")
    p.add_argument("--memory-every", type=positive_int, default=50, metavar="K",
                   help="sample the RSS every K finished runs (default 50)")
    p.add_argument("--no-summary", action="store_true", help="skip the summary and plots")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def fmu_path(arg):
    if arg:
        return pathlib.Path(arg)
    if os.environ.get("FMU_DIR"):
        return pathlib.Path(os.environ["FMU_DIR"]) / "AerostatFTC.fmu"
    return ROOT / "target" / "fmu" / "AerostatFTC.fmu"


def prepare(args):
    """Everything that can be refused, checked before anything runs."""
    if args.workers is not None and args.scheduler:
        raise UsageError("--workers sizes the local cluster; it cannot go with --scheduler")
    if args.scheduler and not SCHEDULER_RE.match(args.scheduler):
        raise UsageError(f"--scheduler {args.scheduler!r} is not an address like tcp://HOST:PORT")
    loaded = configurations.load(args.configurations)
    names = configurations.select(loaded, args.config)
    path = fmu_path(args.fmu)
    if not path.is_file():
        raise UsageError(f"no FMU at {path}: build it with `cargo xtask fmu` or give --fmu")
    from fmpy.model_description import read_model_description

    try:
        md = read_model_description(str(path))
    except Exception as e:  # noqa: BLE001: fmpy raises plain Exceptions on a bad FMU
        raise UsageError(f"{path} is not a readable FMU: {e}") from None
    if md.modelName != "AerostatFTC":
        raise UsageError(f"{path} is {md.modelName}, not AerostatFTC")
    resolved = configurations.resolve_all(loaded, names, md)
    data = path.read_bytes()
    sha = hashlib.sha256(data).hexdigest()
    starts = {v.name: v.start for v in md.modelVariables}
    plant = {k: float(starts[k]) for k in ("rho", "cd_h", "area_h", "f_max")}
    specs = schedule.build_specs(
        campaign_seed=args.seed, n_scenarios=args.scenarios, names=names, resolved=resolved,
        duration_s=args.duration, output_interval_s=OUTPUT_INTERVAL_S, hold=HOLD, plant=plant,
        fmu_sha256=sha,
    )
    out = pathlib.Path(args.out)
    results_path = pathlib.Path(args.results) if args.results else out / "results.jsonl"
    if args.fresh and results_path.exists():
        results_path.unlink()
    dropped = results.repair(results_path)
    rows = results.read(results_path)
    identity = dict(campaign_seed=args.seed, duration_s=args.duration,
                    output_interval_s=OUTPUT_INTERVAL_S, fmu_sha256=sha)
    results.check_identity(rows, identity, resolved, results_path)
    return dict(names=names, resolved=resolved, pairs=configurations.pairs(resolved, md),
                blob=(sha, data), specs=specs, rows=rows, results_path=results_path,
                out=out, dropped=dropped, identity=identity)


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        ctx = prepare(args)
    except (UsageError, configurations.ConfigurationError, results.ResultsError) as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    todo = schedule.pending(ctx["specs"], ctx["rows"])
    total = len(ctx["specs"])
    done_before = total - len(todo)
    where = ("serially in this process" if args.serial else
             f"on the Dask cluster at {args.scheduler}" if args.scheduler else
             f"on a local Dask cluster of {args.workers or len(os.sched_getaffinity(0))} workers")
    print(f"campaign: {args.scenarios} scenarios x {len(ctx['names'])} configurations "
          f"({', '.join(ctx['names'])}) = {total} runs of {args.duration:g} s, "
          f"{done_before} already in {ctx['results_path']}"
          + (f" (dropped a torn last row of {ctx['dropped']} bytes)" if ctx["dropped"] else "")
          + f"; {len(todo)} to run {where}", file=sys.stderr)
    memory = schedule.MemoryLog(args.memory_log, args.memory_every) if args.memory_log else None
    bar = schedule.progress_bar(total, done_before, args.quiet)
    t0 = time.perf_counter()
    cpu0 = time.process_time()
    failed = 0
    try:
        with contextlib.ExitStack() as stack:
            client = None
            if todo and not args.serial:
                # Connect (or start the local cluster) before the results file is touched: a
                # scheduler that does not answer leaves nothing behind.
                workers = args.workers or len(os.sched_getaffinity(0))
                client = stack.enter_context(schedule.client_for(args.scheduler, workers))
            appender = stack.enter_context(results.Appender(ctx["results_path"]))

            def on_row(row):
                nonlocal failed
                appender.append(row)
                failed += row["error"] is not None

            if client is not None:
                schedule.run_dask(client, todo, ctx["blob"], on_row, bar=bar, memory=memory)
            elif todo:
                schedule.run_serial(todo, ctx["blob"], on_row, bar=bar, memory=memory)
    except schedule.ScheduleError as e:
        bar.close()
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    finally:
        if memory is not None:
            memory.close()
    bar.close()
    wall = time.perf_counter() - t0
    client_cpu = time.process_time() - cpu0
    load = os.getloadavg()
    print(f"campaign: ran {len(todo)} runs in {wall:.1f} s wall"
          + (f" ({len(todo) / wall:.2f} runs/s)" if todo and wall > 0 else "")
          + f", {failed} failed; CPU of this process {client_cpu:.1f} s;"
          f" load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}", file=sys.stderr)
    if args.no_summary:
        return 0
    rows = summary.select(results.read(ctx["results_path"]), args.scenarios, ctx["names"])
    meta = dict(ctx["identity"], scenarios=args.scenarios, configurations=ctx["names"],
                configuration_values=ctx["resolved"])
    text = summary.write(rows, ctx["names"], ctx["pairs"], HOLD, meta, ctx["out"])
    print(text)
    print(f"campaign: summary and plots in {ctx['out']}", file=sys.stderr)
    return 0
