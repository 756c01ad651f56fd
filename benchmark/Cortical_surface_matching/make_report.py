#!/usr/bin/env python3
"""Helpers of the cortical matching benchmark (standard library; pictures need matplotlib).

  make_report.py warp IN.off OUT.off AMPLITUDE_MM SEED
      OUT = a rigid motion (10 degrees about a random axis through the centroid, 3 mm along a
      random direction) of x + d(x), d a smooth random warp: per axis the sum of 4 sinusoids
      c sin(w . x + phi), random directions, wavelengths 60-120 mm, scaled so that
      max_i |d(x_i)| = AMPLITUDE_MM. Vertex i of OUT is where vertex i of IN went.
  make_report.py midthickness WHITE.off PIAL.off OUT.off
      the mean of two surfaces with the same connectivity.
  make_report.py report MANIFEST WORK_DIR RESULTS_JSON TABLES_MD PICTURE_DIR
      collects the runs listed in MANIFEST (written by run_benchmark.sh) into the JSON and the
      Markdown tables, and draws the pictures when matplotlib is installed.
"""
import json
import math
import os
import random
import sys


def read_off(path):
    with open(path) as f:
        tokens = []
        for line in f:
            line = line.split('#', 1)[0].strip()
            if line:
                tokens.extend(line.split())
    if tokens[0] != 'OFF':
        raise SystemExit(path + ': not an OFF file')
    nv, nf = int(tokens[1]), int(tokens[2])
    k = 4
    V = []
    for _ in range(nv):
        V.append((float(tokens[k]), float(tokens[k + 1]), float(tokens[k + 2])))
        k += 3
    F = []
    for _ in range(nf):
        n = int(tokens[k])
        F.append(tuple(int(t) for t in tokens[k + 1:k + 1 + n]))
        k += n + 1
    return V, F


def write_off(path, V, F):
    with open(path, 'w') as f:
        f.write('OFF\n%d %d 0\n' % (len(V), len(F)))
        for v in V:
            f.write('%.6f %.6f %.6f\n' % v)
        for t in F:
            f.write('3 %d %d %d\n' % t)


def read_labels(path):
    out = []
    with open(path) as f:
        for line in f:
            line = line.split('#', 1)[0].strip()
            if line:
                out.append(max(0, int(float(line))))
    return out


def unit(rng):
    while True:
        v = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in v))
        if n > 1e-9:
            return [c / n for c in v]


def warp(V, amplitude, seed):
    rng = random.Random(seed)
    waves = []
    for axis in range(3):
        for _ in range(4):
            w = [c * 2 * math.pi / rng.uniform(60, 120) for c in unit(rng)]
            waves.append((axis, w, rng.uniform(0, 2 * math.pi), rng.gauss(0, 1)))
    D = []
    for x in V:
        d = [0.0, 0.0, 0.0]
        for axis, w, phi, c in waves:
            d[axis] += c * math.sin(w[0] * x[0] + w[1] * x[1] + w[2] * x[2] + phi)
        D.append(d)
    scale = amplitude / max(math.sqrt(sum(c * c for c in d)) for d in D)
    a = unit(rng)
    t = [3 * c for c in unit(rng)]
    th = math.radians(10)
    c, s = math.cos(th), math.sin(th)
    # Rodrigues: R = cI + s[a]x + (1-c) a a^T
    K = [[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]]
    R = [[(c if i == j else 0) + s * K[i][j] + (1 - c) * a[i] * a[j] for j in range(3)] for i in range(3)]
    g = [sum(v[i] for v in V) / len(V) for i in range(3)]
    out = []
    for x, d in zip(V, D):
        y = [x[i] + scale * d[i] - g[i] for i in range(3)]
        out.append(tuple(sum(R[i][j] * y[j] for j in range(3)) + g[i] + t[i] for i in range(3)))
    return out


def dist(p, q):
    return math.sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2)


def percentile(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(math.ceil(q * len(xs))) - 1)]


def normal(V, t):
    a, b, c = V[t[0]], V[t[1]], V[t[2]]
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])


def flipped(F, M, Ref):
    n = 0
    for t in F:
        p, q = normal(M, t), normal(Ref, t)
        if p[0] * q[0] + p[1] * q[1] + p[2] * q[2] < 0:
            n += 1
    return n


def boundary(F, labels, a, b):
    """Vertices labelled a with a neighbour labelled b (as label_boundary in the library)."""
    out = set()
    for t in F:
        for i in range(3):
            u, v = t[i], t[(i + 1) % 3]
            if labels[u] == a and labels[v] == b:
                out.add(u)
            if labels[v] == a and labels[u] == b:
                out.add(v)
    return sorted(out)


def curve_distance(P, Q):
    """Symmetric mean closest-point distance of two point sets."""
    if not P or not Q:
        return float('nan')
    ab = sum(min(dist(p, q) for q in Q) for p in P) / len(P)
    ba = sum(min(dist(p, q) for p in P) for q in Q) / len(Q)
    return 0.5 * (ab + ba)


def fmt(x, d=2):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return '-'
    return ('%.' + str(d) + 'f') % x


def report(manifest, work, results_json, tables_md, picture_dir):
    runs = []
    with open(manifest) as f:
        for line in f:
            line = line.rstrip('\n')
            if not line:
                continue
            name, kind, tpl, sub, tlab, slab, held, load, options = line.split('\t')
            path = os.path.join(work, name + '.json')
            if not os.path.exists(path):
                runs.append({'name': name, 'kind': kind, 'options': options, 'status': 'failed (no report)'})
                continue
            with open(path) as g:
                rep = json.load(g)
            run = {'name': name, 'kind': kind, 'options': options, 'load_average_1min': float(load),
                   'report': rep}
            M, F = read_off(os.path.join(work, name + '.off'))
            if kind in ('E1', 'speed'):
                S, _ = read_off(tpl)
                T, TF = read_off(sub)
                n = len(S)
                before = [dist(S[i], T[i]) for i in range(n)]
                after = [dist(M[i], T[i]) for i in range(n)]
                run['vertex_error_mm'] = {'mean_before': sum(before) / n, 'p95_before': percentile(before, 0.95),
                                          'mean_after': sum(after) / n, 'p95_after': percentile(after, 0.95)}
                run['flipped_triangles'] = flipped(F, M, T)
                run['faces'] = len(F)
            if held:
                S, _ = read_off(tpl)
                T, TF = read_off(sub)
                TL, SL = read_labels(tlab), read_labels(slab)
                hd = {}
                for pair in held.split(','):
                    a, b = (int(x) for x in pair.split(':'))
                    bt, bs = boundary(F, TL, a, b), boundary(TF, SL, a, b)
                    Q = [T[i] for i in bs]
                    hd[pair] = {'before': curve_distance([S[i] for i in bt], Q),
                                'after': curve_distance([M[i] for i in bt], Q)}
                run['held_out_curve_distance_mm'] = hd
            runs.append(run)
    with open(results_json, 'w') as f:
        json.dump({'runs': runs}, f, indent=1)
    write_tables(runs, tables_md)
    pictures(runs, work, picture_dir)


# DK's colour-table index 4 (corpus callosum) is medial wall, not one of the protocol's 34
# cortical regions; onavg has no vertex of it, so the all-label mean counts it as Dice 0.
DK_NON_CORTICAL = {'4'}


def cortical_dice(dice):
    values = [v for k, v in dice['per_label'].items() if k not in DK_NON_CORTICAL]
    return sum(values) / len(values) if values else float('nan')


def sec(rep, k):
    return rep['seconds'][k]


def write_tables(runs, path):
    L = ['# Cortical surface matching: benchmark tables', '',
         'Written by `benchmark/Cortical_surface_matching/run_benchmark.sh` (see the manual, section '
         'Evaluation, for what is measured how). Distances in mm, times in seconds; "load" is the '
         '1-minute load average when the run started (2 cores).', '']
    by = lambda k: [r for r in runs if r['kind'] == k and 'report' in r]
    e1 = by('E1') + by('speed')
    if e1:
        L += ['## E1: known answer (fsaverage5 white -> warped fsaverage white)', '',
              '| run | warp (mm) | subject vertices | mean error before | p95 before | mean error after | p95 after | flipped / faces | seconds | load |',
              '|---|---|---|---|---|---|---|---|---|---|']
        for r in e1:
            e = r['vertex_error_mm']
            L.append('| %s | %s | %d | %s | %s | **%s** | %s | %d / %d | %s | %.1f |' % (
                r['name'], r['options'].split('warp=')[1].split()[0] if 'warp=' in r['options'] else '-',
                r['report']['subject_vertices'], fmt(e['mean_before']), fmt(e['p95_before']), fmt(e['mean_after']),
                fmt(e['p95_after']), r['flipped_triangles'], r['faces'], fmt(sec(r['report'], 'total'), 1),
                r['load_average_1min']))
        L.append('')
    e2 = by('E2')
    if e2:
        L += ['## E2: DK labels between different brains', '',
              '| run | options | Dice before | Dice after | Dice after, 34 cortical regions | Dice of S\'s labels on T | curve distance (constrained) before -> after | held-out boundaries: mean curve distance before -> after | seconds | load |',
              '|---|---|---|---|---|---|---|---|---|---|']
        for r in e2:
            rep = r['report']
            cd = '-'
            if 'mean_curve_distance_before' in rep:
                cd = '%s -> %s' % (fmt(rep['mean_curve_distance_before']), fmt(rep['mean_curve_distance_after']))
            hd = r.get('held_out_curve_distance_mm', {})
            hb = [v['before'] for v in hd.values() if not math.isnan(v['before'])]
            ha = [v['after'] for v in hd.values() if not math.isnan(v['after'])]
            hs = '%s -> %s' % (fmt(sum(hb) / len(hb)), fmt(sum(ha) / len(ha))) if hb and ha else '-'
            L.append('| %s | %s | %s | **%s** | %s | %s | %s | %s | %s | %.1f |' % (
                r['name'], r['options'] or 'defaults', fmt(rep['dice_before']['mean'], 3),
                fmt(rep['dice_after']['mean'], 3), fmt(cortical_dice(rep['dice_after']), 3),
                fmt(rep['dice_subject_after']['mean'], 3), cd, hs,
                fmt(sec(rep, 'total'), 1), r['load_average_1min']))
        L.append('')
        L.append('Dice: the mean over the template\'s labels (label 0 left out); the 34 cortical regions '
                 'leave out DK index 4 (corpus callosum, medial wall; onavg has none of it).')
        L.append('')
        L.append('Held-out boundaries (not constrained in any run): ' + ', '.join(
            '%s' % k for k in (e2[0].get('held_out_curve_distance_mm') or {}).keys()) + '.')
        L.append('')
    geo = by('geometry')
    if geo:
        L += ['## Geometry only (fsaverage5 pial -> other brains)', '',
              '| run | subject vertices | Hausdorff before | mean distance before | Hausdorff after | mean distance after | seconds | load |',
              '|---|---|---|---|---|---|---|---|']
        for r in geo:
            rep = r['report']
            L.append('| %s | %d | %s | %s | %s | **%s** | %s | %.1f |' % (
                r['name'], rep['subject_vertices'], fmt(rep['hausdorff_before']), fmt(rep['mean_distance_before']),
                fmt(rep['hausdorff_after']), fmt(rep['mean_distance_after']), fmt(sec(rep, 'total'), 1),
                r['load_average_1min']))
        L.append('')
    ok = [r for r in runs if 'report' in r]
    if ok:
        L += ['## Seconds per stage', '',
              'Wall-clock seconds per stage; "CPU" is the process CPU time of the whole run (all threads), '
              'the measure that depends least on what else runs on the machine.', '',
              '| run | template V | subject V | flattening | matching | mapping | total | CPU | load |',
              '|---|---|---|---|---|---|---|---|---|']
        for r in ok:
            rep = r['report']
            L.append('| %s | %d | %d | %s | %s | %s | %s | %s | %.1f |' % (
                r['name'], rep['template_vertices'], rep['subject_vertices'], fmt(sec(rep, 'flattening'), 1),
                fmt(sec(rep, 'matching'), 1), fmt(sec(rep, 'mapping'), 1), fmt(sec(rep, 'total'), 1),
                fmt(rep['seconds'].get('cpu', float('nan')), 1),
                r['load_average_1min']))
        L.append('')
    bad = [r for r in runs if 'report' not in r]
    for r in bad:
        L.append('- %s: %s' % (r['name'], r['status']))
    with open(path, 'w') as f:
        f.write('\n'.join(L) + '\n')


def pictures(runs, work, picture_dir):
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        print('make_report.py: matplotlib is not installed: no pictures')
        return
    os.makedirs(picture_dir, exist_ok=True)

    def draw(M, F, values, cmap, title, out, vmin=None, vmax=None):
        fig = plt.figure(figsize=(9, 4.5))
        for k, (elev, azim) in enumerate(((0, 180), (0, 0))):  # lateral, medial of a left hemisphere
            ax = fig.add_subplot(1, 2, k + 1, projection='3d')
            X, Y, Z = zip(*M)
            s = ax.plot_trisurf(X, Y, Z, triangles=F, cmap=cmap, linewidth=0, antialiased=False)
            s.set_array([sum(values[i] for i in t) / 3.0 for t in F] if cmap != 'tab20' else
                        [max(set(values[i] for i in t), key=[values[i] for i in t].count) for t in F])
            if vmin is not None:
                s.set_clim(vmin, vmax)
            ax.view_init(elev=elev, azim=azim)
            ax.set_axis_off()
            ax.set_box_aspect((max(X) - min(X), max(Y) - min(Y), max(Z) - min(Z)))
            if k == 1 and cmap != 'tab20':
                fig.colorbar(s, ax=ax, shrink=0.6, label='mm')
        fig.suptitle(title)
        fig.savefig(out, dpi=90, bbox_inches='tight')
        plt.close(fig)
        print('make_report.py: wrote', out)

    for r in runs:
        if 'report' not in r:
            continue
        if r['name'] == 'E2_hcp_default' and os.path.exists(os.path.join(work, r['name'] + '.labels.txt')):
            M, F = read_off(os.path.join(work, r['name'] + '.off'))
            lab = read_labels(os.path.join(work, r['name'] + '.labels.txt'))
            draw(M, F, [v % 20 for v in lab], 'tab20',
                 'fsaverage5 mapped onto HCP S1200 midthickness: HCP DK labels carried to it',
                 os.path.join(picture_dir, 'cortex_hcp_labels.png'))
        if r['name'] == 'E1_warp5':
            M, F = read_off(os.path.join(work, r['name'] + '.off'))
            T, _ = read_off(os.path.join(work, 'fsaverage_white_warp5.off'))
            err = [dist(M[i], T[i]) for i in range(len(M))]
            draw(M, F, err, 'viridis', 'E1, 5 mm warp: vertex error of the mapped fsaverage5 white (mm)',
                 os.path.join(picture_dir, 'cortex_e1_error.png'), 0, 4)


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    cmd = sys.argv[1]
    if cmd == 'warp':
        V, F = read_off(sys.argv[2])
        write_off(sys.argv[3], warp(V, float(sys.argv[4]), int(sys.argv[5])), F)
    elif cmd == 'midthickness':
        W, F = read_off(sys.argv[2])
        P, G = read_off(sys.argv[3])
        if F != G:
            raise SystemExit('midthickness: the surfaces have different faces')
        write_off(sys.argv[4], [tuple(0.5 * (a[i] + b[i]) for i in range(3)) for a, b in zip(W, P)], F)
    elif cmd == 'report':
        report(*sys.argv[2:7])
    else:
        raise SystemExit(__doc__)


if __name__ == '__main__':
    main()
