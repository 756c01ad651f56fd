#!/usr/bin/python3
"""The curvature-enhanced distance on a rigid registration (the text's figure 3.14).

Usage: curvature_distance_experiment.py BIN_DIR MESH_DIR [RESULTS.json]

Template: MESH_DIR/man.off (CGAL's data set) resampled by isotropic remeshing (edge 1% of the
diagonal); target: the template remeshed again (edge 0.8%) and moved rigidly, by each angle
about each axis through the template's centroid and a translation. make_pose_pair resamples
(a bend of 0 degrees moves nothing); the rigid motion is applied here, so the ground truth of
template vertex i is the motion of vertex i. Each pair is matched by
`match_meshes --prior rigid --init plain` (a label-free rigid prior, no spectral start, no
parts) for each curvature weight gamma and smoothing beta, and scored by the correspondence RMS
(% of the target's bounding-box diagonal) against that ground truth; success: RMS < 2%.
Needs numpy (Debian: python3-numpy)."""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location(  # the OFF reader and writer of the cortical benchmark
    "off_io", os.path.join(here, "..", "Cortical_surface_matching", "make_report.py"))
off_io = importlib.util.module_from_spec(spec)
spec.loader.exec_module(off_io)

AXES = {"z (vertical)": (0, 0, 1), "x (left-right)": (1, 0, 0), "y (front-back)": (0, 1, 0)}
ANGLES = [30, 60, 90, 120, 150]
TRANSLATION = np.array([0.1, 0.05, 0.0])  # about 10% of the diagonal
WEIGHTS = [(0, 0)] + [(g, b) for b in (0, 0.2) for g in (1e-10, 1e-9, 3e-9, 1e-8, 1e-7, 1e-6, 1e-4, 1e2)]


def rotation(axis, degrees):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    t = np.radians(degrees)
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K


def resample(bin_dir, source, out, edge, seed, work):
    subprocess.run([os.path.join(bin_dir, "make_pose_pair"), source, "-o", out,
                    "--ground-truth", os.path.join(work, "unused.off"), "--bend", "0,0,0.3,0,0,1,0",
                    "--axis", "1,0,0", "--remesh", str(edge), "--seed", str(seed), "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    V, F = off_io.read_off(out)
    return np.array(V), F


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    bin_dir, mesh_dir = sys.argv[1], sys.argv[2]
    results = sys.argv[3] if len(sys.argv) > 3 else os.path.join(here, "results", "curvature_distance.json")
    work = tempfile.mkdtemp(prefix="curvature_distance_")
    template = os.path.join(work, "template.off")
    X, _ = resample(bin_dir, os.path.join(mesh_dir, "man.off"), template, 0.01, 7, work)
    Y, FY = resample(bin_dir, template, os.path.join(work, "rest.off"), 0.008, 3, work)
    center = X.mean(axis=0)
    runs = []
    for axis_name, axis in AXES.items():
        for angle in ANGLES:
            R = rotation(axis, angle)
            moved = (Y - center) @ R.T + center + TRANSLATION
            truth = (X - center) @ R.T + center + TRANSLATION
            diagonal = float(np.linalg.norm(moved.max(axis=0) - moved.min(axis=0)))
            target = os.path.join(work, "target.off")
            off_io.write_off(target, [tuple(p) for p in moved], FY)
            for gamma, beta in WEIGHTS:
                out, report = os.path.join(work, "out.off"), os.path.join(work, "report.json")
                start = time.time()
                subprocess.run([os.path.join(bin_dir, "match_meshes"), template, target, "-o", out,
                                "--prior", "rigid", "--init", "plain", "--curvature-weight", str(gamma),
                                "--curvature-smoothing", str(beta), "--report", report, "--quiet"],
                               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                wall = time.time() - start
                rep = json.load(open(report))
                error = np.linalg.norm(np.array(off_io.read_off(out)[0]) - truth, axis=1) / diagonal
                rms = 100 * float(np.sqrt(np.mean(error ** 2)))
                runs.append({"axis": axis_name, "degrees": angle, "curvature_weight": gamma,
                             "curvature_smoothing": beta, "correspondence_rms_percent": rms,
                             "success": rms < 2, "pseudo_hausdorff_final": rep["pseudo_hausdorff_final"],
                             "hausdorff_final_percent": 100 * rep["hausdorff_final"] / diagonal,
                             "iterations": rep["iterations"], "seconds": rep["seconds"], "wall_seconds": wall})
                print(f"{axis_name:15} {angle:4} gamma {gamma:7.0e} beta {beta:3} RMS {rms:6.2f}% "
                      f"{'ok' if rms < 2 else '--'} {rep['seconds']:5.1f} s", flush=True)
    setup = {"template": "man.off remeshed, edge 0.01 of the diagonal", "template_vertices": len(X),
             "target": "the template remeshed, edge 0.008, moved rigidly", "target_vertices": len(Y),
             "translation": TRANSLATION.tolist(), "match_meshes": "--prior rigid --init plain (levels by size)",
             "success": "correspondence RMS < 2% of the target's bounding-box diagonal"}
    os.makedirs(os.path.dirname(os.path.abspath(results)), exist_ok=True)
    with open(results, "w") as f:
        json.dump({"setup": setup, "runs": runs}, f, indent=1)
    print("wrote", results)


if __name__ == "__main__":
    main()
