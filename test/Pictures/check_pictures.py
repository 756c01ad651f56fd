#!/usr/bin/env python3
"""Checks of the benchmark plots and the manuals' pictures.

Runs each benchmark's make_report.py on the committed JSON into a temporary directory and
checks that the tables it writes are the committed ones (the tables are generated, never
edited) and, when matplotlib is installed, that each plot is a PNG of a plausible size
(at least 400 x 250 pixels, under 150 KB, as the manuals' pictures). With --build DIR (the
tools' binaries) it also runs scripts/make_pictures --only flows,isosurface into the temporary
directory (seconds; the matching pictures take a match) and checks its PNGs the same way.
Without matplotlib the reports must still write their tables and say that they drew no plot;
the check then exits 77, which CTest reports as skipped.

Usage: check_pictures.py [--build DIR]"""
import argparse
import filecmp
import os
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MATCHING = os.path.join(ROOT, "benchmark", "Surface_mesh_matching")
ISO = os.path.join(ROOT, "benchmark", "Isosurface_compression")
# (report, JSON inputs, committed table, plot, JSON inputs after the plot)
REPORTS = [
    (os.path.join(MATCHING, "make_report.py"),
     [os.path.join(MATCHING, "results", "priors.json"), os.path.join(MATCHING, "results", "levels.json")],
     os.path.join(ROOT, "doc", "Surface_mesh_matching", "benchmark_tables.md"), "time_vs_vertices.png",
     [os.path.join(MATCHING, "results", "scaling.json")]),
    (os.path.join(ISO, "make_report.py"), [os.path.join(ISO, "results", "results.json")],
     os.path.join(ROOT, "doc", "Isosurface_compression", "benchmark_table.md"), "rate_distortion.png", []),
    (os.path.join(ISO, "make_report.py"), [os.path.join(ISO, "results", "sequences.json")],
     os.path.join(ROOT, "doc", "Isosurface_compression", "time_varying_table.md"), "time_varying_rate_distortion.png", []),
]


def png_size(path):
    """(width, height) of a PNG file, None when it is not one."""
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def check_png(name, picture, failures):
    size = png_size(picture) if os.path.exists(picture) else None
    if size is None:
        failures.append(f"{name}: no PNG written")
    elif size[0] < 400 or size[1] < 250 or os.path.getsize(picture) > 150 * 1024:
        failures.append(f"{name}: {size[0]} x {size[1]} pixels, {os.path.getsize(picture)} bytes")
    else:
        print(f"{name}: {size[0]} x {size[1]} pixels, {os.path.getsize(picture) // 1024} KB")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", help="the tools' binaries: also run scripts/make_pictures")
    args = parser.parse_args()
    try:
        import matplotlib  # noqa: F401
        have_matplotlib = True
    except ImportError:
        have_matplotlib = False
    failures = []
    with tempfile.TemporaryDirectory(prefix="benchmark_plots.") as work:
        for report, inputs, committed, plot, later_inputs in REPORTS:
            table, picture = os.path.join(work, os.path.basename(committed)), os.path.join(work, plot)
            done = subprocess.run([sys.executable, report, *inputs, table, picture, *later_inputs],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            name = os.path.relpath(report, ROOT) + " -> " + plot
            if done.returncode != 0:
                failures.append(f"{name}: exit {done.returncode}\n{done.stdout}")
                continue
            if not filecmp.cmp(table, committed, shallow=False):
                failures.append(f"{name}: the table differs from {os.path.relpath(committed, ROOT)}")
            if not have_matplotlib:
                if os.path.exists(picture) or "no plot" not in done.stdout:
                    failures.append(f"{name}: without matplotlib the report should say it drew no plot")
                continue
            check_png(name, picture, failures)
        if args.build and have_matplotlib:
            doc = os.path.join(work, "doc")
            done = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "make_pictures"), "--build", args.build,
                                   "--only", "flows,isosurface", "--doc", doc],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            if done.returncode != 0:
                failures.append(f"make_pictures: exit {done.returncode}\n{done.stdout}")
            else:
                for picture in ("Surface_mesh_flows/fairing.png", "Isosurface_compression/progressive.png"):
                    check_png("make_pictures -> " + picture, os.path.join(doc, picture), failures)
    for f in failures:
        print("FAILED:", f)
    if failures:
        return 1
    if not have_matplotlib:
        print("matplotlib is not installed (Debian: python3-matplotlib): tables checked, plots skipped")
        return 77
    return 0


if __name__ == "__main__":
    sys.exit(main())
