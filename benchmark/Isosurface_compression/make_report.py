#!/usr/bin/env python3
"""Turns the benchmark JSON into a Markdown table and a rate/distortion plot (PNG, matplotlib).

Usage: make_report.py RESULTS.json TABLE.md PLOT.png
       make_report.py B_FRAMES.json TABLE.md
       make_report.py MOTION_MODELS.json TABLE.md
       make_report.py B_FRAME_MOTION.json TABLE.md
       make_report.py --merge-peers CODEC.json PEERS.json OUT.json
       make_report.py --replace RESULTS.json RUN.json...
       make_report.py --factor-table PEERS.json RUN.json...
--merge-peers completes a --codec-only run (CODEC.json) with the Draco and xz points of the
same surfaces from an earlier run (PEERS.json): they do not depend on the codec.
--replace writes into RESULTS.json (a --sequences, --b-frames, --motion-models or
--b-frame-motion results file) the entries of the RUN.json files (runs of the same kind on
some of its sequences, `--sequence A,B`), each in place of the entry with its name (appended
where there is none), so that a rerun of some sequences updates their rows only.
--factor-table prints, per surface and per run (one per tangential factor), the bytes
Draco/codec at the RMS / Hausdorff distance of Draco at 10 bits (the codec's curve
interpolated log-log there; "-" where the curve does not reach it), the Draco points read
from PEERS.json.
"Ratio at equal distortion": for each codec point, the Draco (or baseline) byte count at
the same symmetric RMS distortion, interpolated log-log along the peer's curve, divided by
the codec's byte count (only where the peer's curve covers that distortion).
A --sequences results file (time-varying coding) gives the table of FF against MP bytes at
the median step (1/32) and the MP gain at equal distortion (FF bytes interpolated at each MP
point's RMS), P-frame connectivity coded statically against the predicted-sign contexts
(MP with static connectivity: a run at 1/32), MP with the normal component of the vertex
predictions only, as in the text (a run at 1/32), and rate/distortion curves of FF, MP and Draco
per frame. A --b-frames results file gives, per sequence and B-frame count, the bytes and
RMS at step 1/32, the bytes at the RMS of 0 B-frames at 1/32 (the curve of steps 1/24, 1/32,
1/48 interpolated log-log there) against 0 B-frames, and the times. A --motion-models results
file gives, per sequence and motion model, the bytes at step 1/32 and the gain over FF there
and at equal RMS (FF's steps 1/24, 1/32, 1/48 interpolated log-log at the model's RMS). A
--b-frame-motion results file gives, per sequence, one B-frame with affine leaves against
translations only at step 1/32: bytes of the streams and of their B-frames, the ratios, the
gains over FF and the encode and decode time ratios. Without matplotlib (Debian: python3-matplotlib) the tables are written, the plots not."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # matplotlib_helpers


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


def static_columns(s, f, m):
    if "mp_static_connectivity" not in s:
        return "- | - | -"
    st = s["mp_static_connectivity"][0]
    return (f'{st["p_frame_connectivity_bytes"]} / {m["p_frame_connectivity_bytes"]} | '
            f'{st["bytes"]} ({100 * (1 - st["bytes"] / f["bytes"]):.1f}%) | '
            f'{100 * (1 - m["bytes"] / st["bytes"]):.1f}%')


def normal_prediction_column(s, f):
    if "mp_normal_prediction" not in s:
        return "-"
    n = s["mp_normal_prediction"][0]
    return f'{n["bytes"]} ({100 * (1 - n["bytes"] / f["bytes"]):.1f}%)'


def sequence_table(data):
    lines = [
        "| sequence | stream version | frames | grid | vertices per frame | bytes FF | bytes MP | gain at step 1/32 | "
        "MP gain at equal RMS (range over steps) | P-frames | predicted vertices | motion share of MP | "
        "RMS FF / MP at 1/32 | MP decode fps | MP encode s/frame | "
        "P-frame connectivity bytes static / contexts | bytes MP static connectivity (gain over FF) | "
        "gain of the contexts | bytes MP normal-only vertex prediction (gain over FF) |",
        "|---|---:|---:|---|---:|---:|---:|---:|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    for s in data["sequences"]:
        f = min(s["ff"], key=lambda p: abs(p["normal_step"] - 1 / 32))
        m = min(s["mp"], key=lambda p: abs(p["normal_step"] - 1 / 32))
        gains = [1 - 1 / r for r in ratios(s["mp"], s["ff"])]
        dims = "x".join(str(d) for d in s["dims"])
        lines.append(
            f'| {s["name"]} | {s["stream_version"]} | {s["frames"]} | {dims} | {s["vertices"] // s["frames"]} | {f["bytes"]} | '
            f'{m["bytes"]} | {100 * (1 - m["bytes"] / f["bytes"]):.1f}% | '
            f'{fmt_range([100 * g for g in gains])}{"%" if gains else ""} | {m["p_frames"]} / {s["frames"] - 1} | '
            f'{100 * m["predicted_vertices"] / s["vertices"]:.0f}% | {100 * m["motion_bytes"] / m["bytes"]:.1f}% | '
            f'{f["rms"]:.2e} / {m["rms"]:.2e} | {1 / m["decode_seconds_per_frame"]:.0f} | '
            f'{m["encode_seconds_per_frame"]:.2f} | {static_columns(s, f, m)} | {normal_prediction_column(s, f)} |')
    return "\n".join(lines) + "\n"


B_FRAME_PREAMBLE = """# B-frames, measured

Written by `make_report.py` from `benchmark/Isosurface_compression/results/b_frames.json`
(`benchmark_isosurface_compression --b-frames --frames 9`, run by `run_benchmark.sh`).
Set-up: the generated sequences at 129^3, 9 frames each, motion prediction with the default
options and 0, 1, 2 or 3 B-frames between the reference frames (9 frames: references every
(N + 1)-th frame and the last), each at normal steps 1/24, 1/32 and 1/48. Distortion: per
frame the symmetric RMS vertex-to-surface distance to the uncompressed dual-contouring
surface, the RMS over the frames, relative to the first frame's bounding-box diagonal.
"Bytes at the RMS of 0 B-frames": the B-frame run's bytes interpolated log-log along its three
steps at the RMS of the 0-B-frame run at step 1/32 (equal distortion); "change" against the
0-B-frame bytes at 1/32. Times per frame on a 2-core machine shared with other work (encoding
one run, decoding the fastest of three), so only large differences in them mean anything.

"""


def b_frame_table(data):
    lines = [
        "| sequence | stream version | frames | vertices per frame | B-frames | P / B-frames | bytes at 1/32 | RMS at 1/32 | "
        "bytes at the RMS of 0 B-frames | change | encode s/frame | decode fps |",
        "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|",
    ]
    for s in data["b_frame_runs"]:
        base = min(s["mp_b0"], key=lambda p: abs(p["normal_step"] - 1 / 32))
        for b in range(4):
            curve = s[f"mp_b{b}"]
            m = min(curve, key=lambda p: abs(p["normal_step"] - 1 / 32))
            equal = interpolate(curve, base["rms"], "rms")
            change = f"{round(100 * (equal / base['bytes'] - 1), 1) + 0.0:+.1f}%" if equal else "-"  # no -0.0
            lines.append(
                f'| {s["name"]} | {s["stream_version"]} | {s["frames"]} | {s["vertices"] // s["frames"]} | {b} | '
                f'{m["p_frames"]} / {m["b_frames"]} | {m["bytes"]} | {m["rms"]:.3e} | '
                f'{f"{equal:.0f}" if equal else "-"} | {change} | {m["encode_seconds_per_frame"]:.2f} | '
                f'{1 / m["decode_seconds_per_frame"]:.0f} |')
    return "\n".join(lines) + "\n"


MOTION_MODEL_PREAMBLE = """# Motion models, measured

Written by `make_report.py` from `benchmark/Isosurface_compression/results/motion_models.json`
(`benchmark_isosurface_compression --motion-models`, run by `run_benchmark.sh`). Set-up: each
sequence at normal step 1/32 frame by frame (FF) and with motion prediction under five motion
models (translations only: fixed 8^3 blocks with the predictive search within +-4 voxels; fixed
8^3 blocks with the hierarchical search within +-32; 16^3 macroblocks split down to 8^3; split
down to 4^3; and the default, split down to 4^3 with affine leaves of 8^3 and 16^3, each P-frame
also coded with translations only and the smaller coding kept), FF also at steps 1/24 and 1/48. "Gain": 1 - MP bytes / FF bytes at step 1/32; "at equal
RMS": against the FF bytes interpolated log-log along FF's three steps at the MP run's RMS
distance to the uncompressed surfaces (per frame the symmetric RMS vertex-to-surface distance,
the RMS over the frames, relative to the first frame's bounding-box diagonal). Times per frame
on a 2-core machine shared with other work (encoding one run, decoding the fastest of three).

"""

MOTION_MODELS = [("mp_fixed8_predictive_r4", "8^3 predictive +-4"), ("mp_fixed8_hierarchical", "8^3 hierarchical"),
                 ("mp_variable16to8_hierarchical", "16^3->8^3 hierarchical"),
                 ("mp_variable16to4_translation", "16^3->4^3 hierarchical, translations"),
                 ("mp_variable16to4_hierarchical", "16^3->4^3 hierarchical, affine leaves (default)")]


def motion_model_table(data):
    head = " | ".join(f"{label}: bytes (gain / at equal RMS)" for _, label in MOTION_MODELS)
    lines = [
        f"| sequence | frames | vertices per frame | bytes FF | {head} | predicted vertices (default) | "
        "motion share (default) | RMS FF / default | encode s/frame (default) | decode fps FF / default |",
        "|---|---:|---:|---:|" + "---:|" * len(MOTION_MODELS) + "---:|---:|---|---:|---:|",
    ]
    for s in data["sequences"]:
        f = s["ff"][0]
        cells = []
        for key, _ in MOTION_MODELS:
            if key not in s:
                cells.append("-")
                continue
            m = s[key][0]
            equal = interpolate(s["ff_steps"], m["rms"], "rms") if "ff_steps" in s else None
            at_rms = f"{100 * (1 - m['bytes'] / equal):.1f} %" if equal else "-"
            cells.append(f'{m["bytes"]} ({100 * (1 - m["bytes"] / f["bytes"]):.1f} % / {at_rms})')
        d = s["mp_variable16to4_hierarchical"][0]
        lines.append(
            f'| {s["name"]} | {s["frames"]} | {s["vertices"] // s["frames"]} | {f["bytes"]} | {" | ".join(cells)} | '
            f'{100 * d["predicted_vertices"] / s["vertices"]:.0f} % | {100 * d["motion_bytes"] / d["bytes"]:.1f} % | '
            f'{f["rms"]:.3e} / {d["rms"]:.3e} | {d["encode_seconds_per_frame"]:.2f} | '
            f'{1 / f["decode_seconds_per_frame"]:.0f} / {1 / d["decode_seconds_per_frame"]:.0f} |')
    return "\n".join(lines) + "\n"


B_FRAME_MOTION_PREAMBLE = """# B-frames with affine leaves, measured

Written by `make_report.py` from `benchmark/Isosurface_compression/results/b_frame_motion.json`
(`benchmark_isosurface_compression --b-frame-motion`, run by `run_benchmark.sh`). Set-up: each
sequence at normal step 1/32 with motion prediction and one B-frame between the reference frames
(every second frame and the last a reference frame), with translations only (P- and B-frames)
and with the default affine leaves (each P- and B-frame also coded with translations only and
the smaller coding kept); 0 B-frames (default options) and frame by frame (FF, also at steps
1/24 and 1/48) for reference. "Gain": 1 - bytes / FF bytes at step 1/32; "at equal RMS": against
the FF bytes interpolated log-log along FF's three steps at the run's RMS distance to the
uncompressed surfaces (per frame the symmetric RMS vertex-to-surface distance, the RMS over the
frames, relative to the first frame's bounding-box diagonal). "Affine / translations": the
ratios of the whole streams' bytes, of the B-frames' bytes, and of the encoding and decoding
times per frame (encoding one run, decoding the fastest of three, on a 2-core machine shared
with other work, the two runs one after the other).

"""


def b_frame_motion_table(data):
    lines = [
        "| sequence | frames | vertices per frame | bytes FF | 0 B-frames: bytes (gain / at equal RMS) | "
        "1 B-frame, translations: bytes (gain / at equal RMS) | B-frames' bytes | "
        "1 B-frame, affine: bytes (gain / at equal RMS) | B-frames' bytes | B-frames' affine blocks | "
        "affine / translations: bytes | B-frames' bytes | encode time | decode time |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]

    def gains(s, m, f):
        equal = interpolate(s["ff_steps"], m["rms"], "rms")
        at_rms = f"{100 * (1 - m['bytes'] / equal):.1f} %" if equal else "-"
        return f'{m["bytes"]} ({100 * (1 - m["bytes"] / f["bytes"]):.1f} % / {at_rms})'

    for s in data["b_frame_motion"]:
        f = min(s["ff_steps"], key=lambda p: abs(p["normal_step"] - 1 / 32))
        b0, t, a = s["mp_b0"][0], s["mp_b1_translation"][0], s["mp_b1"][0]
        lines.append(
            f'| {s["name"]} | {s["frames"]} | {s["vertices"] // s["frames"]} | {f["bytes"]} | {gains(s, b0, f)} | '
            f'{gains(s, t, f)} | {t["b_frame_section_bytes"]} | {gains(s, a, f)} | {a["b_frame_section_bytes"]} | '
            f'{a["b_frame_affine_blocks"]} | {a["bytes"] / t["bytes"]:.4f} | '
            f'{a["b_frame_section_bytes"] / t["b_frame_section_bytes"]:.4f} | '
            f'{a["encode_seconds_per_frame"] / t["encode_seconds_per_frame"]:.2f} | '
            f'{a["decode_seconds_per_frame"] / t["decode_seconds_per_frame"]:.2f} |')
    return "\n".join(lines) + "\n"


def plot(data, path, key="datasets", series=None, x="bits_per_vertex", xlabel="bits per vertex"):
    """Small multiples, one panel per surface: rate (x) against RMS / diagonal (y), log where
    the data of all panels span a decade, one series per coder; without matplotlib, none."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib_helpers import save_png, set_scales
    except ImportError:
        print("make_report.py: matplotlib is not installed: no plot")
        return
    series = series or {"codec": "this codec", "draco": "Draco", "xz_baseline": "xz baseline"}
    ds = data[key]
    cols = 4
    rows = (len(ds) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows + 0.5), dpi=100, squeeze=False)
    points = [{name: sorted((p[x], p["rms"]) for p in d[name] if p["rms"] > 0) for name in series} for d in ds]
    every = [p for panel in points for ps in panel.values() for p in ps]  # one scale for all panels
    for ax, d, panel in zip(axes.flat, ds, points):
        for k, (name, label) in enumerate(series.items()):
            if panel[name]:  # a coder's colour is the same in every panel, even where another has no points
                ax.plot(*zip(*panel[name]), "o-", color=f"C{k}", markersize=3, label=label)
        set_scales(ax, [px for px, _ in every], [py for _, py in every])
        ax.set_title(d["name"], fontsize=9)
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_ylabel("RMS / diagonal", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.flat[len(ds):]:
        ax.set_axis_off()
    legend = {}
    for ax in axes.flat:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    fig.legend(legend.values(), legend.keys(), loc="lower center", ncol=len(legend))
    fig.tight_layout(rect=(0, 0.5 / (2.6 * rows + 0.5), 1, 1))
    save_png(fig, path)
    plt.close(fig)
    print("make_report.py: wrote", path)


def merge_peers(codec_file, peers_file, out_file):
    data = json.load(open(codec_file))
    peers = {d["name"]: d for d in json.load(open(peers_file))["datasets"]}
    for d in data["datasets"]:
        for key in ("draco", "xz_baseline"):
            if not d[key]:
                d[key] = peers[d["name"]][key]
    json.dump(data, open(out_file, "w"), indent=1)


def replace_entries(results_file, runs):
    data = json.load(open(results_file))
    key = next(k for k in ("b_frame_runs", "b_frame_motion", "sequences") if k in data)
    for run in runs:
        for entry in json.load(open(run))[key]:
            names = [e["name"] for e in data[key]]
            if entry["name"] in names:
                data[key][names.index(entry["name"])] = entry
            else:
                data[key].append(entry)
            print(f'make_report.py: {results_file}: {entry["name"]} from {run}')
    open(results_file, "w").write(compact_json(data, key))


def compact_json(data, key):
    """The results files' layout: an entry's scalars on one line, then each of its point lists
    with a point per line."""
    def entry(e):
        scalars = {k: v for k, v in e.items() if not (isinstance(v, list) and v and isinstance(v[0], dict))}
        lists = [(k, v) for k, v in e.items() if k not in scalars]
        head = "    " + json.dumps(scalars)[:-1]
        body = ",\n".join(f'      "{k}": [\n' + ",\n".join("        " + json.dumps(p) for p in v) + "\n      ]"
                          for k, v in lists)
        return head + (",\n" + body + "\n    }" if lists else "}")
    top = [f'  "{k}": {json.dumps(v)}' for k, v in data.items() if k != key]
    top.append(f'  "{key}": [\n' + ",\n".join(entry(e) for e in data[key]) + "\n  ]")
    return "{\n" + ",\n".join(top) + "\n}\n"


def ratio_at_draco(codec, draco, bits, metric):
    peer = min(draco, key=lambda p: abs(p["quantization_bits"] - bits))
    b = interpolate(codec, peer[metric], metric)
    return None if b is None or peer[metric] <= 0 else peer["bytes"] / b


def factor_table(peers_file, runs, bits=10):
    peers = {d["name"]: d for d in json.load(open(peers_file))["datasets"]}
    runs = [json.load(open(r)) for r in runs]
    names = [d["name"] for d in runs[0]["datasets"]]
    lines = ["| surface | " + " | ".join(f'factor {r.get("tangential_factor", 4):g}' for r in runs) + " |",
             "|---|" + "---:|" * len(runs)]
    fmt = lambda x: "-" if x is None else f"{x:.2f}"
    for name in names:
        cells = []
        for r in runs:
            d = next((d for d in r["datasets"] if d["name"] == name), None)
            if d is None:
                cells.append("n/a")
                continue
            draco = peers[name]["draco"]
            cells.append(f'{fmt(ratio_at_draco(d["codec"], draco, bits, "rms"))} / '
                         f'{fmt(ratio_at_draco(d["codec"], draco, bits, "hausdorff")) if d["hausdorff_measured"] else "-"}')
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main():
    if sys.argv[1] == "--merge-peers":
        merge_peers(*sys.argv[2:5])
        return
    if sys.argv[1] == "--replace":
        replace_entries(sys.argv[2], sys.argv[3:])
        return
    if sys.argv[1] == "--factor-table":
        sys.stdout.write(factor_table(sys.argv[2], sys.argv[3:]))
        return
    data = json.load(open(sys.argv[1]))
    if "normal_step" in data and "sequences" in data:
        open(sys.argv[2], "w").write(MOTION_MODEL_PREAMBLE + motion_model_table(data))
        return
    if "b_frame_motion" in data:
        open(sys.argv[2], "w").write(B_FRAME_MOTION_PREAMBLE + b_frame_motion_table(data))
        return
    if "b_frame_runs" in data:
        open(sys.argv[2], "w").write(B_FRAME_PREAMBLE + b_frame_table(data))
        return
    if "sequences" in data:
        open(sys.argv[2], "w").write(sequence_table(data))
        plot(data, sys.argv[3], "sequences",
             {"ff": "frame by frame", "mp": "motion prediction", "draco": "Draco per frame"}, "bytes", "bytes")
        return
    open(sys.argv[2], "w").write(table(data))
    plot(data, sys.argv[3])


if __name__ == "__main__":
    main()
