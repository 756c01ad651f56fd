#!/usr/bin/env python3
"""Turns the benchmark JSON into a Markdown table and an SVG rate/distortion plot.

Usage: make_report.py RESULTS.json TABLE.md PLOT.svg
"Ratio at equal distortion": for each codec point, the Draco (or baseline) byte count at
the same symmetric RMS distortion, interpolated log-log along the peer's curve, divided by
the codec's byte count (only where the peer's curve covers that distortion)."""
import json
import math
import sys


def interpolate(curve, value, metric):
    pts = sorted((p[metric], p["bytes"]) for p in curve if p[metric] > 0)
    for (r0, b0), (r1, b1) in zip(pts, pts[1:]):
        if r0 <= value <= r1:
            if r1 == r0:
                return b0
            t = (math.log(value) - math.log(r0)) / (math.log(r1) - math.log(r0))
            return math.exp(math.log(b0) + t * (math.log(b1) - math.log(b0)))
    return None


def ratios(codec, peer, metric="rms"):
    out = []
    for p in codec:
        if p[metric] <= 0:
            continue
        b = interpolate(peer, p[metric], metric)
        if b is not None:
            out.append(b / p["bytes"])
    return out


def fmt_range(r):
    if not r:
        return "n/a"
    return f"{min(r):.2f}-{max(r):.2f}" if len(r) > 1 else f"{r[0]:.2f}"


def table(data):
    lines = [
        "| surface | vertices | codec bits/vertex at step 1/32 (connectivity + geometry) | RMS | Hausdorff | Draco 12-bit bits/vertex | Draco RMS | bytes Draco/codec at equal RMS | bytes Draco/codec at equal Hausdorff | bytes xz-baseline/codec at equal RMS |",
        "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for d in data["datasets"]:
        v = d["vertices"]
        c = min(d["codec"], key=lambda p: abs(p["normal_step"] - 1 / 32))
        dr = min(d["draco"], key=lambda p: abs(p["quantization_bits"] - 12))
        conn = 8 * c["connectivity_bytes"] / v
        geom = 8 * c["geometry_bytes"] / v
        h = f'{c["hausdorff"]:.2e}' if d["hausdorff_measured"] else "-"
        lines.append(
            f'| {d["name"]} | {v} | {c["bits_per_vertex"]:.2f} ({conn:.2f} + {geom:.2f}) | '
            f'{c["rms"]:.2e} | {h} | {dr["bits_per_vertex"]:.2f} | {dr["rms"]:.2e} | '
            f'{fmt_range(ratios(d["codec"], d["draco"]))} | '
            f'{fmt_range(ratios(d["codec"], d["draco"], "hausdorff")) if d["hausdorff_measured"] else "-"} | '
            f'{fmt_range(ratios(d["codec"], d["xz_baseline"]))} |')
    return "\n".join(lines) + "\n"


def svg(data):
    """Small multiples: bits/vertex (x, log) against RMS/diagonal (y, log)."""
    ds = data["datasets"]
    cols, w, h, m = 3, 300, 220, 45
    rows = (len(ds) + cols - 1) // cols
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{cols * w}" height="{rows * h + 30}" '
           'font-family="sans-serif" font-size="10">',
           '<rect width="100%" height="100%" fill="white"/>']
    colours = {"codec": "#d62728", "draco": "#1f77b4", "xz_baseline": "#2ca02c"}
    for i, name in enumerate(colours):
        out.append(f'<text x="{10 + 130 * i}" y="{rows * h + 20}" fill="{colours[name]}">'
                   f'{"this codec" if name == "codec" else name}</text>')
    for k, d in enumerate(ds):
        ox, oy = (k % cols) * w, (k // cols) * h
        pts = [(p["bits_per_vertex"], p["rms"]) for s in colours for p in d[s] if p["rms"] > 0]
        xs = [math.log10(x) for x, _ in pts]
        ys = [math.log10(y) for _, y in pts]
        x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
        sx = lambda x: ox + m + (math.log10(x) - x0) / (x1 - x0 or 1) * (w - m - 10)
        sy = lambda y: oy + h - 30 - (math.log10(y) - y0) / (y1 - y0 or 1) * (h - 50)
        out.append(f'<text x="{ox + m}" y="{oy + 12}" font-weight="bold">{d["name"]}</text>')
        out.append(f'<line x1="{ox + m}" y1="{oy + h - 30}" x2="{ox + w - 10}" y2="{oy + h - 30}" stroke="black"/>')
        out.append(f'<line x1="{ox + m}" y1="{oy + 20}" x2="{ox + m}" y2="{oy + h - 30}" stroke="black"/>')
        out.append(f'<text x="{ox + m}" y="{oy + h - 18}">{10 ** x0:.2g}</text>')
        out.append(f'<text x="{ox + w - 60}" y="{oy + h - 18}">{10 ** x1:.2g} bits/vertex</text>')
        out.append(f'<text x="{ox + 2}" y="{oy + h - 32}">{10 ** y0:.1e}</text>')
        out.append(f'<text x="{ox + 2}" y="{oy + 28}">{10 ** y1:.1e}</text>')
        for s, c in colours.items():
            line = " ".join(f'{sx(p["bits_per_vertex"]):.1f},{sy(p["rms"]):.1f}'
                            for p in sorted(d[s], key=lambda p: p["bits_per_vertex"]) if p["rms"] > 0)
            out.append(f'<polyline points="{line}" fill="none" stroke="{c}" stroke-width="1.5"/>')
    out.append('<text x="10" y="{}">y: symmetric RMS distance / bbox diagonal (log)</text>'.format(rows * h + 5))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    data = json.load(open(sys.argv[1]))
    open(sys.argv[2], "w").write(table(data))
    open(sys.argv[3], "w").write(svg(data))


if __name__ == "__main__":
    main()
