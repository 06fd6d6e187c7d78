#!/usr/bin/env python3
"""Prepare the default hull data/hulls/dtc281.stl from the DTC container ship of Debian's
openfoam-examples (examples/resources/geometry/DTC-scaled.stl.gz, model scale 1:59.407, still
waterline z = 0.244 m, 116,062 triangles, closed).

Steps (each printed with its numbers):
 1. get the geometry: --source FILE, or the cache ($XDG_CACHE_HOME or ~/.cache)/detune, where
    `apt-get download openfoam-examples` + `dpkg-deb --fsys-tarfile | tar -x` put it;
 2. scale affinely to the thesis ship (Table 3.1): Lpp 281 m, B 32.3 m, T 11.8 m
    (model Lpp = 355/59.407 m from the AP at x = 0, B = 51/59.407 m, T = 0.244 m);
 3. cut at the deck height (default 24.0 m above the keel, D/T = 2.03) and close the deck;
 4. decimate with quadric error metrics (PyPI fast-simplification), then split every edge
    longer than --max-edge (conforming midpoint splits), the decimation target searched so the
    result has about --panels triangles; quadric decimation keeps the curved bulb, bilge and
    stern with few panels but leaves huge panels on the flat side and bottom; the wave
    pressure, interpolated linearly over a panel, needs panels small against the wave length
    (error ~ (k h)^2 / 8), hence the edge limit;
 5. check: closed (every edge in two triangles, once each way), outward (signed volume > 0),
    displaced volume at T within 0.5 % of the full-resolution hull;
 6. write binary STL (x forward from the AP, y port, z up, keel at z = 0).

Run: .venv/bin/python -m detune_tools.prepare_hull [--panels 4000] [--out data/hulls/dtc281.stl]
"""
import argparse
import gzip
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np

MEMBER = "./usr/share/doc/openfoam-examples/examples/resources/geometry/DTC-scaled.stl.gz"
SCALE = 59.407
MODEL_LPP, MODEL_B, MODEL_T = 355.0 / SCALE, 51.0 / SCALE, 0.244
LPP, BEAM, DRAUGHT = 281.0, 32.3, 11.8


def cache_dir():
    return os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "detune")


def fetch_source():
    """The DTC STL from the openfoam-examples .deb, downloaded once into the cache."""
    cache = cache_dir()
    path = os.path.join(cache, MEMBER)
    if os.path.exists(path):
        return path
    os.makedirs(cache, exist_ok=True)
    debs = [f for f in os.listdir(cache) if f.startswith("openfoam-examples_") and f.endswith(".deb")]
    if not debs:
        print("prepare_hull: apt-get download openfoam-examples (36 MB) into", cache)
        if subprocess.run(["apt-get", "download", "openfoam-examples"], cwd=cache).returncode != 0:
            # A fresh machine may have no package lists yet.
            subprocess.run(["apt-get", "update", "-qq"], check=True)
            subprocess.run(["apt-get", "download", "openfoam-examples"], cwd=cache, check=True)
        debs = [f for f in os.listdir(cache) if f.startswith("openfoam-examples_") and f.endswith(".deb")]
    deb = os.path.join(cache, sorted(debs)[-1])
    tar = subprocess.Popen(["dpkg-deb", "--fsys-tarfile", deb], stdout=subprocess.PIPE)
    subprocess.run(["tar", "-x", "-C", cache, MEMBER], stdin=tar.stdout, check=True)
    tar.wait()
    return path


def read_stl(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rb") as f:
        data = f.read()
    if len(data) >= 84 and len(data) == 84 + 50 * struct.unpack("<I", data[80:84])[0]:
        n = struct.unpack("<I", data[80:84])[0]
        rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                            count=n, offset=84)
        tri = rec["v"].astype(np.float64)
    else:
        vals = [l.split()[1:4] for l in data.decode().splitlines() if l.strip().startswith("vertex")]
        tri = np.array(vals, dtype=np.float64).reshape(-1, 3, 3)
    pts, inv = np.unique(tri.reshape(-1, 3), axis=0, return_inverse=True)
    faces = inv.reshape(-1, 3)
    keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    return pts, faces[keep]


def area_vectors(p, f):
    return 0.5 * np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])


def signed_volume(p, f):
    return np.einsum("ij,ij->i", p[f[:, 0]], np.cross(p[f[:, 1]], p[f[:, 2]])).sum() / 6.0


def check_closed(p, f, what):
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    directed = np.unique(e, axis=0, return_counts=True)
    if (directed[1] != 1).any():
        raise SystemExit(f"prepare_hull: {what}: a directed edge is used twice (orientation or manifold)")
    und = np.sort(e, axis=1)
    _, c = np.unique(und, axis=0, return_counts=True)
    if (c != 2).any():
        raise SystemExit(f"prepare_hull: {what}: {int((c != 2).sum())} edges not shared by exactly two triangles")
    v = signed_volume(p, f)
    if v <= 0:
        raise SystemExit(f"prepare_hull: {what}: signed volume {v} <= 0 (normals inwards)")
    return v


def clip_below(p, f, z0):
    """Triangles of the part z <= z0 (cut edges interpolated, new points shared by edge)."""
    p = list(map(tuple, p))
    below = np.array([q[2] <= z0 for q in p])
    out, new = [], {}

    def cut(i, j):
        key = (min(i, j), max(i, j))
        if key not in new:
            a, b = np.array(p[i]), np.array(p[j])
            s = (z0 - a[2]) / (b[2] - a[2])
            x = a + s * (b - a)
            x[2] = z0
            new[key] = len(p)
            p.append(tuple(x))
        return new[key]

    for t in f:
        w = below[t]
        n = int(w.sum())
        if n == 3:
            out.append(tuple(t))
        elif n == 0:
            continue
        else:
            t = list(t)
            w = list(w)
            while not (w[0] and (n == 1 or w[1])):
                t = t[1:] + t[:1]
                w = w[1:] + w[:1]
            if n == 1:
                out.append((t[0], cut(t[0], t[1]), cut(t[0], t[2])))
            else:
                a, b = cut(t[1], t[2]), cut(t[0], t[2])
                out.append((t[0], t[1], a))
                out.append((t[0], a, b))
    return np.array(p), np.array(out, dtype=np.int64)


def cap_top(p, f, z0):
    """Close the cut at z0 with a fan from the centroid of the cut outline (star-shaped check)."""
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    s = {tuple(x) for x in e.tolist()}
    boundary = [(a, b) for a, b in e.tolist() if (b, a) not in s]
    if not boundary:
        return p, f
    bv = np.array(sorted({a for a, _ in boundary}))
    c = p[bv].mean(axis=0)
    c[2] = z0
    ci = len(p)
    p = np.vstack([p, c])
    cap = np.array([(b, a, ci) for a, b in boundary], dtype=np.int64)
    n = area_vectors(p, cap)
    if (n[:, 2] <= 0).any():
        raise SystemExit("prepare_hull: the deck outline is not star-shaped from its centroid; "
                         "choose another --deck height")
    return p, np.vstack([f, cap])


def displaced_volume(p, f, t):
    """Volume below z = t of the closed hull: integral of (z - t) n_z over the part below t."""
    q, g = clip_below(p, f, t)
    n = area_vectors(q, g)
    zc = q[g].mean(axis=1)[:, 2]
    return float(((zc - t) * n[:, 2]).sum())


def split_long_edges(p, f, max_edge):
    p = np.array(p)
    f = np.array(f)
    for _ in range(30):
        e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        ue, inv = np.unique(e, axis=0, return_inverse=True)
        length = np.linalg.norm(p[ue[:, 0]] - p[ue[:, 1]], axis=1)
        long_ = length > max_edge
        if not long_.any():
            break
        mid = np.full(len(ue), -1, dtype=np.int64)
        mid[long_] = len(p) + np.arange(long_.sum())
        p = np.vstack([p, 0.5 * (p[ue[long_, 0]] + p[ue[long_, 1]])])
        m = mid[inv].reshape(3, -1).T  # midpoints of edges 01, 12, 20 per triangle
        out = []
        for t, mm in zip(f.tolist(), m.tolist()):
            a, b, c = t
            m1, m2, m3 = mm
            k = (m1 >= 0) + (m2 >= 0) + (m3 >= 0)
            if k == 0:
                out.append((a, b, c))
            elif k == 3:
                out += [(a, m1, m3), (m1, b, m2), (m3, m2, c), (m1, m2, m3)]
            else:
                # rotate so that the split edges come first: (a,b) [and (b,c)]
                for _ in range(3):
                    if (k == 1 and m1 >= 0) or (k == 2 and m1 >= 0 and m2 >= 0):
                        break
                    a, b, c = b, c, a
                    m1, m2, m3 = m2, m3, m1
                if k == 1:
                    out += [(a, m1, c), (m1, b, c)]
                else:
                    out += [(a, m1, m2), (m1, b, m2), (a, m2, c)]
        f = np.array(out, dtype=np.int64)
    return p, f


def write_stl(path, p, f):
    n = area_vectors(p, f)
    nn = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    rec = np.zeros(len(f), dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]))
    rec["n"] = nn
    rec["v"] = p[f]
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "wb") as out:
        out.write(b"detune dtc281 (tools/prepare_hull.py) x fwd from AP, y port, z up".ljust(80, b" "))
        out.write(struct.pack("<I", len(f)))
        out.write(rec.tobytes())
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", help="DTC-scaled.stl(.gz); default: extracted from openfoam-examples")
    ap.add_argument("--out", default="data/hulls/dtc281.stl")
    ap.add_argument("--panels", type=int, default=4800, help="target number of triangles (default 4800)")
    ap.add_argument("--max-edge", type=float, default=12.0, help="longest panel edge [m] (default 12)")
    ap.add_argument("--deck", type=float, default=24.0, help="deck height above the keel [m] (default 24)")
    ap.add_argument("--force", action="store_true", help="rebuild even if --out exists")
    a = ap.parse_args()
    if os.path.exists(a.out) and not a.force:
        print(f"prepare_hull: {a.out} exists (use --force to rebuild)")
        return 0
    import fast_simplification  # PyPI fast-simplification (quadric decimation)

    src = a.source or fetch_source()
    p, f = read_stl(src)
    print(f"prepare_hull: {src}: {len(f)} triangles, {len(p)} vertices")
    check_closed(p, f, "source")
    p = p * np.array([LPP / MODEL_LPP, BEAM / MODEL_B, DRAUGHT / MODEL_T])
    p, f = clip_below(p, f, a.deck)
    p, f = cap_top(p, f, a.deck)
    vol_closed = check_closed(p, f, "cut at the deck")
    v_full = displaced_volume(p, f, DRAUGHT)
    print(f"prepare_hull: scaled to Lpp {LPP} m, B {BEAM} m, T {DRAUGHT} m, cut at {a.deck} m: "
          f"{len(f)} triangles, closed volume {vol_closed:.1f} m^3, displaced at T {v_full:.1f} m^3")

    target = a.panels
    best = None
    for _ in range(8):
        pts, fac = fast_simplification.simplify(p.astype(np.float64), f.astype(np.int64),
                                                target_reduction=1.0 - target / len(f))
        pts, fac = split_long_edges(np.asarray(pts, dtype=np.float64), np.asarray(fac, dtype=np.int64),
                                    a.max_edge)
        n = len(fac)
        if best is None or abs(n - a.panels) < abs(len(best[1]) - a.panels):
            best = (pts, fac)
        if abs(n - a.panels) <= 0.03 * a.panels:
            break
        target = max(100, int(target * a.panels / n))
    pts, fac = best
    # Decimation may move a keel vertex a few cm below z = 0; the file convention puts the keel
    # at z = 0 (the draught is measured from it), so clamp.
    pts = pts.copy()
    pts[:, 2] = np.maximum(pts[:, 2], 0.0)
    vol = check_closed(pts, fac, "simplified")
    v = displaced_volume(pts, fac, DRAUGHT)
    dv = (v - v_full) / v_full
    edge = max(np.linalg.norm(pts[fac[:, i]] - pts[fac[:, (i + 1) % 3]], axis=1).max() for i in range(3))
    print(f"prepare_hull: {len(fac)} triangles, {len(pts)} vertices, longest edge {edge:.2f} m, "
          f"closed volume {vol:.1f} m^3, displaced at T {v:.1f} m^3 ({100 * dv:+.3f} % of full resolution)")
    if abs(dv) > 0.005:
        raise SystemExit("prepare_hull: displaced volume differs by more than 0.5 % from full resolution; "
                         "raise --panels")
    write_stl(a.out, pts, fac)
    print(f"prepare_hull: wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
