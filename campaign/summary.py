"""The campaign's summary: tables (Markdown and JSON) and plots, from the results rows.

- Per configuration: runs, failed runs, held rate with its 95 % Wilson score interval, and the
  median and 95th percentile of every metric over the runs that did not fail.
- Per pair (qp, pinv) of configurations that differ only in the allocator: the differences
  qp - pinv on the same scenarios (median, and the 5th and 95th percentiles), how many
  scenarios have qp lower, higher or equal, and the two-sided exact sign test's p-value (ties
  left out); for `held` the discordant scenarios (held by one allocator only), tested the same
  way (the exact McNemar test).
- Plots: `distributions.png` (every metric, the configurations side by side) and
  `held_vs_severity.png` (held rate against the scenario severity of `campaign.scenarios.describe`,
  in quintile bins, and against the number of stuck propellers).
"""

import json
import math
import pathlib

import numpy as np

from .worker import METRICS

Z95 = 1.959963984540054  # two-sided 95 % standard normal quantile

LABELS = {
    "rms_position_m": ("RMS position error", "m"),
    "final_position_m": ("final position error", "m"),
    "settled_max_m": ("max position error, settled interval", "m"),
    "rms_yaw_deg": ("RMS yaw error", "deg"),
    "time_saturated_s": ("time saturated (allocator flag)", "s"),
    "time_at_f_max_s": ("time some f_cmd = f_max", "s"),
    "peak_alloc_error_N": ("peak alloc_error", "N"),
    "angle_reversals": ("angle reversals", "count"),
    "servo_travel_rad_s": ("servo travel", "rad/s"),
    "fallback_samples": ("qp fallback samples", "count"),
    "time_to_hold_s": ("time to hold", "s"),
}


def wilson(k, n, z=Z95):
    """Wilson score interval of a binomial proportion k / n: (low, high); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # The interval contains p; at k = 0 or k = n rounding can put an end a few ulps past it
    # (a negative error bar for the plots), so the ends are clamped to p as well as to [0, 1].
    return max(0.0, min(p, centre - half)), min(1.0, max(p, centre + half))


def sign_test(positive, negative):
    """Two-sided exact sign test: p = min(1, 2 P(X <= min(pos, neg))), X ~ Bin(pos + neg, 1/2)."""
    n = positive + negative
    if n == 0:
        return 1.0
    k = min(positive, negative)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def select(rows, n_scenarios, names):
    """The rows of this campaign's scenarios and configurations."""
    return [r for r in rows if r["scenario"] < n_scenarios and r["configuration"] in names]


def per_configuration(rows, names):
    out = {}
    for name in names:
        mine = [r for r in rows if r["configuration"] == name]
        ok = [r for r in mine if r["error"] is None]
        held = sum(bool(r["held"]) for r in ok)
        low, high = wilson(held, len(ok))
        stats = {}
        for m in METRICS:
            x = np.array([r[m] for r in ok], dtype=float)
            stats[m] = dict(
                median=float(np.median(x)) if len(x) else None,
                p95=float(np.percentile(x, 95)) if len(x) else None,
            )
        out[name] = dict(runs=len(mine), failed=len(mine) - len(ok), held=held,
                         held_rate=held / len(ok) if ok else None, held_ci95=[low, high],
                         metrics=stats)
    return out


def paired(rows, qp, pinv):
    """Differences qp - pinv over the scenarios where both ran without error."""
    a = {r["scenario"]: r for r in rows if r["configuration"] == qp and r["error"] is None}
    b = {r["scenario"]: r for r in rows if r["configuration"] == pinv and r["error"] is None}
    common = sorted(set(a) & set(b))
    out = dict(qp=qp, pinv=pinv, scenarios=len(common), metrics={})
    for m in METRICS:
        d = np.array([a[s][m] - b[s][m] for s in common], dtype=float)
        lower, higher = int(np.sum(d < 0)), int(np.sum(d > 0))
        out["metrics"][m] = dict(
            median=float(np.median(d)) if len(d) else None,
            p5=float(np.percentile(d, 5)) if len(d) else None,
            p95=float(np.percentile(d, 95)) if len(d) else None,
            qp_lower=lower,
            qp_higher=higher,
            ties=len(d) - lower - higher,
            sign_test_p=sign_test(lower, higher),
        )
    only_qp = sum(bool(a[s]["held"]) and not b[s]["held"] for s in common)
    only_pinv = sum(bool(b[s]["held"]) and not a[s]["held"] for s in common)
    out["held"] = dict(only_qp=only_qp, only_pinv=only_pinv,
                       both=sum(bool(a[s]["held"]) and bool(b[s]["held"]) for s in common),
                       sign_test_p=sign_test(only_qp, only_pinv))
    return out


def fmt(x, digits=3):
    if x is None:
        return "-"
    if isinstance(x, int) or float(x).is_integer() and abs(x) >= 1000:
        return f"{x:.0f}"
    ax = abs(x)
    if ax == 0:
        return "0"
    if ax >= 100:
        return f"{x:.0f}"
    if ax >= 1:
        return f"{x:.{max(digits - 1, 1)}f}" if ax < 10 else f"{x:.1f}"
    return f"{x:.{digits}g}"


def p_value(p):
    return "< 1e-4" if p < 1e-4 else f"{p:.2g}"


def markdown(summary):
    names = list(summary["configurations"])
    conf = summary["configurations"]
    lines = [
        "| configuration | runs | failed | held | held rate (95 % Wilson CI) |",
        "|---|---|---|---|---|",
    ]
    for n in names:
        c = conf[n]
        rate = "-" if c["held_rate"] is None else (
            f"{100 * c['held_rate']:.1f} % ({100 * c['held_ci95'][0]:.1f} to "
            f"{100 * c['held_ci95'][1]:.1f} %)"
        )
        lines.append(f"| {n} | {c['runs']} | {c['failed']} | {c['held']} | {rate} |")
    lines += ["", "Median / 95th percentile per run:", ""]
    lines.append("| metric | " + " | ".join(names) + " |")
    lines.append("|---|" + "---|" * len(names))
    for m in METRICS:
        label, unit = LABELS[m]
        cells = [f"{fmt(conf[n]['metrics'][m]['median'])} / {fmt(conf[n]['metrics'][m]['p95'])}"
                 for n in names]
        lines.append(f"| {label} ({unit}) | " + " | ".join(cells) + " |")
    for p in summary["pairs"]:
        lines += [
            "",
            f"Paired differences {p['qp']} - {p['pinv']} on the same {p['scenarios']} scenarios "
            "(qp lower : higher : equal; two-sided exact sign test, ties left out):",
            "",
            "| metric | median | 5th - 95th percentile | qp lower : higher : equal | sign test p |",
            "|---|---|---|---|---|",
        ]
        for m in METRICS:
            d = p["metrics"][m]
            label, unit = LABELS[m]
            lines.append(
                f"| {label} ({unit}) | {fmt(d['median'])} | {fmt(d['p5'])} to {fmt(d['p95'])} | "
                f"{d['qp_lower']} : {d['qp_higher']} : {d['ties']} | {p_value(d['sign_test_p'])} |"
            )
        h = p["held"]
        lines.append(
            f"| held | held by both {h['both']}, by qp only {h['only_qp']}, by pinv only "
            f"{h['only_pinv']} | | | {p_value(h['sign_test_p'])} |"
        )
    return "\n".join(lines) + "\n"


def severity_bins(rows, n_bins=5):
    """Quantile bin edges of the scenario severity (each scenario counted once)."""
    by_scenario = {r["scenario"]: r["severity"] for r in rows}
    s = np.array(sorted(by_scenario.values()))
    if len(s) == 0:
        return np.array([0.0, 1.0])
    edges = np.quantile(s, np.linspace(0, 1, n_bins + 1))
    edges[-1] += 1e-9
    return np.unique(edges)


def plot_distributions(rows, names, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = 4
    rows_n = math.ceil(len(METRICS) / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(4.2 * cols, 3.3 * rows_n))
    for ax, m in zip(axes.flat, METRICS):
        data = [np.array([r[m] for r in rows if r["configuration"] == n and r["error"] is None],
                         dtype=float) for n in names]
        ax.boxplot(data, whis=(5, 95), showfliers=True, flierprops=dict(markersize=2, alpha=0.4))
        ax.set_xticks(range(1, len(names) + 1), names, rotation=25, ha="right", fontsize=7)
        label, unit = LABELS[m]
        ax.set_title(f"{label} ({unit})", fontsize=8)
        allx = np.concatenate([d for d in data if len(d)]) if any(len(d) for d in data) else []
        positive = [x for x in allx if x > 0]
        if len(positive) and max(positive) / max(min(positive), 1e-12) > 100:
            # Spans decades (runaway runs beside sub-metre ones): a symmetric log axis keeps both
            # visible and keeps zeros.
            # Every metric is >= 0: the axis starts at 0, linear up to the decade of the
            # smallest positive value.
            linthresh = 10.0 ** math.floor(math.log10(max(min(positive), 1e-3)))
            ax.set_yscale("symlog", linthresh=linthresh)
            # A decade of headroom, so a box or whisker at the largest value stays visible.
            ax.set_ylim(0.0, 10.0 * max(positive))
        ax.grid(True, alpha=0.3, axis="y")
    for ax in list(axes.flat)[len(METRICS):]:
        ax.axis("off")
    fig.suptitle("per-run metrics by configuration (box: quartiles and median; whiskers: "
                 "5th-95th percentile; dots: beyond)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# The scenarios by how many propellers are stuck: (label, test on a row).
STUCK_GROUPS = [("0", lambda r: r["n_stuck"] == 0), ("1", lambda r: r["n_stuck"] == 1),
                ("2+", lambda r: r["n_stuck"] >= 2)]


def held_rates(groups, offset):
    """The held rate of each non-empty group of rows, at x = the group's index + `offset`, with
    the 95 % Wilson interval as error bars: (xs, rates, below, above)."""
    xs, ys, lo, hi = [], [], [], []
    for g, inside in enumerate(groups):
        if not inside:
            continue
        k = sum(bool(r["held"]) for r in inside)
        low, high = wilson(k, len(inside))
        xs.append(g + offset)
        ys.append(k / len(inside))
        lo.append(k / len(inside) - low)
        hi.append(high - k / len(inside))
    return xs, ys, lo, hi


def plot_held(rows, names, hold, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r["error"] is None]
    edges = severity_bins(ok)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5))
    width = 0.8 / max(len(names), 1)
    for j, n in enumerate(names):
        mine = [r for r in ok if r["configuration"] == n]
        offset = (j - (len(names) - 1) / 2) * width
        bins = [[r for r in mine if edges[b] <= r["severity"] < edges[b + 1]]
                for b in range(len(edges) - 1)]
        xs, ys, lo, hi = held_rates(bins, offset)
        ax1.errorbar(xs, ys, yerr=[lo, hi], fmt="o-", capsize=3, label=n, markersize=4)
        xs2, ys2, lo2, hi2 = held_rates([[r for r in mine if test(r)] for _, test in STUCK_GROUPS],
                                        offset)
        ax2.errorbar(xs2, ys2, yerr=[lo2, hi2], fmt="o", capsize=3, label=n, markersize=5)
    n_scen = {r["scenario"] for r in ok}
    per_bin = [sum(1 for s in {r["scenario"]: r["severity"] for r in ok}.values()
                   if edges[b] <= s < edges[b + 1]) for b in range(len(edges) - 1)]
    ax1.set_xticks(range(len(edges) - 1),
                   [f"{edges[b]:.2f}-{edges[b + 1]:.2f}\n({per_bin[b]} sc.)"
                    for b in range(len(edges) - 1)], fontsize=7)
    ax1.set_xlabel("scenario severity (propellers' worth of lost authority), quintile bins")
    ax1.set_ylabel("held rate (95 % Wilson interval)")
    ax1.set_ylim(-0.02, 1.02)
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=8)
    stuck_counts = [sum(1 for r in ok if r["configuration"] == names[0] and t(r))
                    for _, t in STUCK_GROUPS] if names else [0] * len(STUCK_GROUPS)
    ax2.set_xticks(range(len(STUCK_GROUPS)),
                   [f"{g} stuck\n({c} sc.)" for (g, _), c in zip(STUCK_GROUPS, stuck_counts)])
    ax2.set_ylabel("held rate (95 % Wilson interval)")
    ax2.set_xlabel("stuck propellers in the scenario")
    ax2.legend(fontsize=8)
    ax2.set_ylim(-0.02, 1.02)
    ax2.grid(True, alpha=0.3)
    fig.suptitle(f"held: final error and every {hold['window_s']:.0f} s window of the last "
                 f"{100 * hold['settled_fraction']:.0f} % of the run within {hold['radius_m']:.0f} m "
                 f"of the target ({len(n_scen)} scenarios)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write(rows, names, pairs, hold, meta, out):
    """Writes summary.md, summary.json and the plots into `out`; returns the Markdown."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = dict(meta=meta, hold=hold, configurations=per_configuration(rows, names),
                   pairs=[paired(rows, a, b) for a, b in pairs])
    table = markdown(summary)
    head = (
        f"# Fault campaign: {meta['scenarios']} scenarios x {len(names)} configurations\n\n"
        f"Campaign seed {meta['campaign_seed']}, {meta['duration_s']:g} s per run at "
        f"{meta['output_interval_s']:g} s, FMU sha256 {meta['fmu_sha256'][:16]}. "
        f"Held: final position error <= {hold['radius_m']:g} m and no {hold['window_s']:g} s "
        f"window of the settled interval (the last {100 * hold['settled_fraction']:g} % of the "
        f"run) with an error above it.\n\n"
    )
    (out / "summary.md").write_text(head + table)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    plot_distributions(rows, names, out / "distributions.png")
    plot_held(rows, names, hold, out / "held_vs_severity.png")
    return head + table
