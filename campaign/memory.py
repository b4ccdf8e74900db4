"""`python -m campaign.memory CSV`: the figures of a `--memory-log` file.

For each worker process: its resident set size at the first sample, after the warm-up (the
first sample at or after `--warmup` runs of the campaign, default 100: the first runs load the
FMU library, numpy's and fmpy's modules and grow the allocator's arenas), at the last sample,
the largest, and the least-squares slope of RSS over campaign runs after the warm-up, in KiB
per 100 runs.
"""

import argparse
import csv
import sys

import numpy as np


def figures(path, warmup):
    by_worker = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            by_worker.setdefault((row["worker"], row["pid"]), []).append(
                (int(row["runs_done"]), int(row["rss_bytes"])))
    out = []
    for (name, pid), samples in sorted(by_worker.items()):
        runs = np.array([s[0] for s in samples], dtype=float)
        rss = np.array([s[1] for s in samples], dtype=float) / 2**20
        after = runs >= warmup
        slope = (float(np.polyfit(runs[after], rss[after], 1)[0]) * 100 * 1024
                 if after.sum() >= 2 else float("nan"))
        out.append(dict(worker=name, pid=pid, samples=len(samples), first_mib=rss[0],
                        warm_mib=rss[after][0] if after.any() else float("nan"),
                        last_mib=rss[-1], peak_mib=rss.max(), last_runs=int(runs[-1]),
                        slope_kib_per_100_runs=slope))
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m campaign.memory", description=__doc__)
    p.add_argument("csv")
    p.add_argument("--warmup", type=int, default=100)
    args = p.parse_args(argv)
    print("| worker (pid) | samples | RSS first | after warm-up | last | peak | slope after warm-up |")
    print("|---|---|---|---|---|---|---|")
    for f in figures(args.csv, args.warmup):
        print(f"| {f['worker']} ({f['pid']}) | {f['samples']} | {f['first_mib']:.1f} MiB | "
              f"{f['warm_mib']:.1f} MiB | {f['last_mib']:.1f} MiB | {f['peak_mib']:.1f} MiB | "
              f"{f['slope_kib_per_100_runs']:+.0f} KiB per 100 runs |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
