#!/usr/bin/env python3
"""Turns the matching benchmark's JSON into Markdown tables and a plot (PNG, with matplotlib).

Usage: make_report.py PRIORS.json LEVELS.json TABLES.md PLOT.png [SCALING.json]
PRIORS.json: every case x prior x distance (levels by size), the peer and the scaling run.
SCALING.json: a scaling run of its own (with and without the neighbourhood limit), used in place
of the priors run's.
LEVELS.json: single level against coarse to fine (articulated prior).
The plot: seconds of a whole match against template vertices (single level, coarse to fine),
and seconds per flow iteration against P + Q (the scaling run), log where the data span a
decade; without matplotlib (Debian: python3-matplotlib) the tables are written, the plot not."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # matplotlib_helpers


def num(v, digits=2):
    return "-" if v is None else f"{v:.{digits}f}"


def prior_table(runs):
    out = ["| case | distance | method / prior | corr. RMS % | within 2 % | Hausdorff % | landmarks % | iterations | seconds |",
           "|---|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in runs:
        method = r["method"] if r["method"] != "match_meshes" else r["prior"]
        if r["method"] == "arap_icp":
            method = "peer: ARAP ICP"
        out.append(f'| {r["case"]} | {r["distance"] or "-"} | {method} | {num(r.get("correspondence_rms_percent"))} | '
                   f'{num(r.get("share_within_2_percent"), 3)} | {num(r.get("hausdorff_percent"))} | '
                   f'{num(r.get("landmark_error_percent"))} | {r.get("iterations", "-")} | {num(r.get("seconds"), 1)} |')
    return "\n".join(out) + "\n"


DEFAULT_BUDGET = 300  # Matching_options::iterations_per_stage


def level_pairs(runs):
    """(single, multi) match_meshes runs of each case at the default iteration budget."""
    by_case = {}
    for r in runs:
        if r["method"] == "match_meshes" and int(r.get("iterations_per_stage", DEFAULT_BUDGET)) == DEFAULT_BUDGET:
            by_case.setdefault(r["case"], {})[int(r["levels_requested"])] = r
    return [(c, d.get(1), d.get(0)) for c, d in by_case.items()]


def budget_table(runs):
    """Every budget of both modes, and the speed-up at equal accuracy: the time of the fastest
    single-level run at least as close to the ground truth as a coarse-to-fine run, over it."""
    by_case = {}
    for r in runs:
        if r["method"] == "match_meshes":
            by_case.setdefault(r["case"], []).append(r)
    out = ["| case | mode | steps per stage | iterations | seconds | corr. RMS % | Hausdorff % | speed-up at equal or better RMS |",
           "|---|---|---:|---:|---:|---:|---:|---:|"]
    for case, rs in by_case.items():
        for r in rs:
            r.setdefault("iterations_per_stage", DEFAULT_BUDGET)
        single = [r for r in rs if int(r["levels_requested"]) == 1]
        for r in sorted(rs, key=lambda r: (-int(r["levels_requested"] == 1), r["iterations_per_stage"])):
            multi = int(r["levels_requested"]) != 1
            speedup = "-"
            if multi:
                as_good = [x["seconds"] for x in single
                           if x["correspondence_rms_percent"] <= r["correspondence_rms_percent"]]
                speedup = f'{min(as_good) / r["seconds"]:.1f}x' if as_good else "no single-level run as close"
            out.append(f'| {case} | {"coarse to fine" if multi else "single level"} | {r["iterations_per_stage"]:.0f} | '
                       f'{r["iterations"]:.0f} | {num(r["seconds"], 1)} | {num(r["correspondence_rms_percent"])} | '
                       f'{num(r["hausdorff_percent"])} | {speedup} |')
    return "\n".join(out) + "\n"


def levels_table(runs):
    out = ["| case | template vertices | levels (template/target vertices: iterations, seconds) | before / after the levels, s | corr. RMS % single / multi | Hausdorff % single / multi | seconds single / multi | speed-up |",
           "|---|---:|---|---:|---:|---:|---:|---:|"]
    for case, single, multi in level_pairs(runs):
        if not single or not multi:
            continue
        per_level = "; ".join(f"{p}/{q}: {i}, {s:.1f} s" for p, q, i, s in multi["levels"])
        around = f'{num(multi.get("preparation_seconds"), 1)} / {num(multi.get("correspondence_seconds"), 1)}'
        out.append(f'| {case} | {single["template_vertices"]:.0f} | {per_level} | {around} | '
                   f'{num(single.get("correspondence_rms_percent"))} / {num(multi.get("correspondence_rms_percent"))} | '
                   f'{num(single["hausdorff_percent"])} / {num(multi["hausdorff_percent"])} | '
                   f'{num(single["seconds"], 1)} / {num(multi["seconds"], 1)} | {single["seconds"] / multi["seconds"]:.1f}x |')
    return "\n".join(out) + "\n"


def scaling_table(scaling):
    with_limits = any("neighbourhood_limit" in s for s in scaling)
    if not with_limits:
        out = ["| P + Q | seconds per iteration | microseconds per iteration and vertex |", "|---:|---:|---:|"]
    else:
        out = ["| P + Q | neighbourhood limit | seconds per iteration | microseconds per iteration and vertex | "
               "the level alone, microseconds | peak memory, MB |", "|---:|---:|---:|---:|---:|---:|"]
    for s in scaling:
        n = s["template_vertices"] + s["target_vertices"]
        row = f'| {n:.0f} | '
        if with_limits:
            limit = s.get("neighbourhood_limit", 0)
            row += f'{limit:.0f} | ' if limit else 'none | '
        row += f'{s["seconds_per_iteration"]:.4f} | {1e6 * s["seconds_per_iteration"] / n:.2f} |'
        if with_limits:
            row += (f' {1e6 * s["level_seconds_per_iteration"] / n:.2f} | {s["peak_resident_megabytes"]:.0f} |'
                    if "level_seconds_per_iteration" in s else ' - | - |')
        out.append(row)
    return "\n".join(out) + "\n"


def plot(levels_runs, scaling, path):
    """Seconds against sizes, log where they span a decade; without matplotlib, none."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib_helpers import save_png, set_scales
    except ImportError:
        print("make_report.py: matplotlib is not installed: no plot")
        return
    # one pair per template size: the cases bent twice as far share their sizes with the others
    pairs = [(s, m) for c, s, m in level_pairs(levels_runs) if s and m and not c.endswith("-strong")]
    panels = [("whole match (articulated prior, pseudo-Hausdorff)", "template vertices", "seconds per match",
               [("single level", "o-", [(s["template_vertices"], s["seconds"]) for s, _ in pairs]),
                ("coarse to fine", "s-", [(m["template_vertices"], m["seconds"]) for _, m in pairs])])]
    if scaling:
        limits = sorted({s.get("neighbourhood_limit", 0) for s in scaling})
        panels.append(("one explicit flow iteration (nearest form)", "template + target vertices (P + Q)",
                       "seconds per iteration",
                       [("quasi-rigid prior" + (f", neighbourhood limit {limit:.0f}" if limit else
                                                ", no neighbourhood limit" if len(limits) > 1 else ", pseudo-Hausdorff"),
                         "o-" if not limit else "s-",
                         [(s["template_vertices"] + s["target_vertices"], s["seconds_per_iteration"])
                          for s in scaling if s.get("neighbourhood_limit", 0) == limit]) for limit in limits]))
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.8), dpi=100, squeeze=False)
    for ax, (title, xlabel, ylabel, series) in zip(axes[0], panels):
        for name, style, points in series:
            ax.plot(*zip(*sorted(points)), style, label=name)
        set_scales(ax, [x for *_, ps in series for x, _ in ps], [y for *_, ps in series for _, y in ps])
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    save_png(fig, path)
    plt.close(fig)
    print("make_report.py: wrote", path)


def main():
    priors = json.load(open(sys.argv[1]))
    levels = json.load(open(sys.argv[2]))
    # the scaling run of its own (results/scaling.json) when given, else the priors run's
    scaling = json.load(open(sys.argv[5]))["scaling"] if len(sys.argv) > 5 else priors.get("scaling", [])
    text = ("## Priors and distances (levels chosen by size)\n\n" + prior_table(priors["runs"]) +
            "\n## Single level against coarse to fine (articulated prior, pseudo-Hausdorff)\n\n" +
            levels_table(levels["runs"]) +
            "\n## Time against accuracy (iteration budgets of both modes)\n\n" + budget_table(levels["runs"]) +
            "\n## Scaling: one explicit iteration against P + Q\n\n" + scaling_table(scaling))
    open(sys.argv[3], "w").write(text)
    plot(levels["runs"], scaling, sys.argv[4])


if __name__ == "__main__":
    main()
