#!/usr/bin/env python3
"""Turns the matching benchmark's JSON into Markdown tables and an SVG plot.

Usage: make_report.py PRIORS.json LEVELS.json TABLES.md PLOT.svg
PRIORS.json: every case x prior x distance (levels by size), the peer and the scaling run.
LEVELS.json: single level against coarse to fine (articulated prior).
The plot: seconds of a whole match against template vertices (single level, coarse to fine),
and seconds per flow iteration against P + Q (the scaling run), both log-log."""
import json
import math
import sys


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
    out = ["| P + Q | seconds per iteration | microseconds per iteration and vertex |", "|---:|---:|---:|"]
    for s in scaling:
        n = s["template_vertices"] + s["target_vertices"]
        out.append(f'| {n:.0f} | {s["seconds_per_iteration"]:.4f} | {1e6 * s["seconds_per_iteration"] / n:.2f} |')
    return "\n".join(out) + "\n"


def panel(ox, w, h, title, xlabel, ylabel, series):
    """A log-log panel; series = [(name, colour, [(x, y), ...])]."""
    m = 55
    pts = [p for _, _, ps in series for p in ps if p[0] > 0 and p[1] > 0]
    xs = [math.log10(x) for x, _ in pts]
    ys = [math.log10(y) for _, y in pts]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    sx = lambda x: ox + m + (math.log10(x) - x0) / (x1 - x0 or 1) * (w - m - 15)
    sy = lambda y: h - 40 - (math.log10(y) - y0) / (y1 - y0 or 1) * (h - 80)
    out = [f'<text x="{ox + m}" y="18" font-weight="bold">{title}</text>',
           f'<line x1="{ox + m}" y1="{h - 40}" x2="{ox + w - 15}" y2="{h - 40}" stroke="black"/>',
           f'<line x1="{ox + m}" y1="30" x2="{ox + m}" y2="{h - 40}" stroke="black"/>',
           f'<text x="{ox + m}" y="{h - 25}">{10 ** x0:.3g}</text>',
           f'<text x="{ox + w - 120}" y="{h - 25}">{10 ** x1:.3g} {xlabel}</text>',
           f'<text x="{ox + 2}" y="{h - 42}">{10 ** y0:.2g}</text>',
           f'<text x="{ox + 2}" y="38">{10 ** y1:.2g}</text>',
           f'<text x="{ox + m + 5}" y="45">{ylabel}</text>']
    for k, (name, colour, ps) in enumerate(series):
        ps = sorted(p for p in ps if p[0] > 0 and p[1] > 0)
        line = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in ps)
        out.append(f'<polyline points="{line}" fill="none" stroke="{colour}" stroke-width="1.5"/>')
        out += [f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="2.5" fill="{colour}"/>' for x, y in ps]
        out.append(f'<text x="{ox + m + 10}" y="{62 + 14 * k}" fill="{colour}">{name}</text>')
    return out


def svg(levels_runs, scaling):
    w, h = 420, 300
    # one pair per template size: the cases bent twice as far share their sizes with the others
    pairs = [(s, m) for c, s, m in level_pairs(levels_runs) if s and m and not c.endswith("-strong")]
    single = [(s["template_vertices"], s["seconds"]) for s, _ in pairs]
    multi = [(m["template_vertices"], m["seconds"]) for _, m in pairs]
    per_iteration = [(s["template_vertices"] + s["target_vertices"], s["seconds_per_iteration"]) for s in scaling]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * w}" height="{h}" font-family="sans-serif" font-size="10">',
           '<rect width="100%" height="100%" fill="white"/>']
    out += panel(0, w, h, "whole match (articulated prior)", "template vertices", "seconds",
                 [("single level", "#1f77b4", single), ("coarse to fine", "#d62728", multi)])
    if per_iteration:
        out += panel(w, w, h, "one explicit flow iteration (nearest form)", "P + Q", "seconds",
                     [("quasi-rigid prior, pseudo-Hausdorff", "#2ca02c", per_iteration)])
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    priors = json.load(open(sys.argv[1]))
    levels = json.load(open(sys.argv[2]))
    scaling = priors.get("scaling", [])
    text = ("## Priors and distances (levels chosen by size)\n\n" + prior_table(priors["runs"]) +
            "\n## Single level against coarse to fine (articulated prior, pseudo-Hausdorff)\n\n" +
            levels_table(levels["runs"]) +
            "\n## Time against accuracy (iteration budgets of both modes)\n\n" + budget_table(levels["runs"]) +
            "\n## Scaling: one explicit iteration against P + Q\n\n" + scaling_table(scaling))
    open(sys.argv[3], "w").write(text)
    open(sys.argv[4], "w").write(svg(levels["runs"], scaling))


if __name__ == "__main__":
    main()
