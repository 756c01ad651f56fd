#!/usr/bin/env python3
"""How far a time-varying surface moves per frame along its normal: for each pair of
consecutive frames, the distance of every vertex of frame i + 1 to frame i's surface (sampled on
its triangles at a quarter of their edges, so the error is a small fraction of a voxel), in
voxels. The frames are OFF meshes on one common box, e.g. decoded from a fine frame-by-frame
stream, as for the manual's Enright numbers:

  E=../shared/data/volumes/synthetic_enright
  isocodec encode $E/enright_*.vdb --isovalue 0 --mode ff --step 0.0078125 -o ff.isoc
  isocodec decode ff.isoc -o frame_%02d.off
  surface_displacement.py 0.0078125 frame_*.off     # the voxel size (world units), the frames

Needs numpy and scipy (Debian: python3-numpy, python3-scipy)."""
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_off(path):
    with open(path) as f:
        lines = [l for l in f.read().split("\n") if l.strip() and not l.startswith("#")]
    assert lines[0].strip() == "OFF", path + ": not an OFF file"
    nv, nf = map(int, lines[1].split()[:2])
    v = np.array([list(map(float, l.split()[:3])) for l in lines[2:2 + nv]])
    t = np.array([list(map(int, l.split()[1:4])) for l in lines[2 + nv:2 + nv + nf]])
    return v, t


def surface_samples(v, t, k=4):
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    out = [v]
    for i in range(k + 1):
        for j in range(k + 1 - i):
            out.append(a + (i / k) * (b - a) + (j / k) * (c - a))
    return np.vstack(out)


def main():
    voxel = float(sys.argv[1])
    frames = [read_off(p) for p in sys.argv[2:]]
    every = []
    for i in range(len(frames) - 1):
        d = cKDTree(surface_samples(*frames[i])).query(frames[i + 1][0])[0] / voxel
        every.append(d)
        print(f"{i} -> {i + 1}: {len(d)} vertices, mean {d.mean():.2f}, median {np.median(d):.2f}, "
              f"90th percentile {np.percentile(d, 90):.2f}, max {d.max():.2f} voxels")
    d = np.concatenate(every)
    print(f"all: mean {d.mean():.2f}, median {np.median(d):.2f}, 90th percentile {np.percentile(d, 90):.2f} voxels; "
          f"more than 1 voxel {100 * (d > 1).mean():.0f} %, more than 2 voxels {100 * (d > 2).mean():.0f} %")


if __name__ == "__main__":
    main()
