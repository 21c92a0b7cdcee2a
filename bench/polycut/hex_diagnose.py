#!/usr/bin/python3
"""Where the worst hexes and the Hausdorff maxima of a PolyCube hex mesh are.

Reads DIR/hex.mesh and DIR/grid.mesh (the same hexes in grid units, written by
polycut_hex_stages) and the input surface. For the worst hexes: scaled Jacobian, padding or core
hex, the PolyCube feature at its boundary vertices (from the inside cells around each boundary grid
vertex: 1 convex corner, 2 convex edge, 4 face, 6 concave edge, 3/5/7 concave corners), the part's
thickness in cells along each axis through it (1-2: a thin part or a short PolyCube edge), the
corner angles of its boundary quads on the input (a quad angle near 180 degrees bounds the hex's
scaled Jacobian by sin(angle): the two quad edges are two of the three edges of that corner). For
the Hausdorff distance (dense samples, both ways): the maximum, where it is, the feature of the
nearest hex boundary vertex and the input's dihedral angle there.
Usage: hex_diagnose.py DIR MESH [--worst N]
"""
import argparse, json, os, sys
from collections import Counter

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from hausdorff_check import boundary_quads, samples, distance  # noqa: E402
from hex_quality import read_medit, scaled_jacobian  # noqa: E402
from polycube_check import load_mesh  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

KIND = {1: "convex corner", 2: "convex edge", 3: "concave corner (3)", 4: "face", 5: "concave corner (5)",
        6: "concave edge", 7: "concave corner (7)", 8: "interior"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("mesh")
    ap.add_argument("--worst", type=int, default=12)
    a = ap.parse_args()
    V, H = read_medit(os.path.join(a.dir, "hex.mesh"))
    G, _ = read_medit(os.path.join(a.dir, "grid.mesh"))
    SV, SF = (np.asarray(x) for x in load_mesh(a.mesh)[:2])
    SV, SF = SV.astype(float), SF.astype(int)
    diag = float(np.linalg.norm(SV.max(0) - SV.min(0)))
    sj = scaled_jacobian(V, H)
    Q = boundary_quads(H)
    on_boundary = np.zeros(len(V), bool)
    on_boundary[Q.ravel()] = True
    integer = np.all(np.abs(G - np.round(G)) < 1e-9, axis=1)
    # Padding hexes: bottom = inner copies (non-integer), top = a boundary quad.
    padding = ~np.all(integer[H], axis=1) & np.all(on_boundary[H[:, 4:]], axis=1) & ~np.any(on_boundary[H[:, :4]], axis=1)
    core = ~padding
    cells = {tuple(c) for c in np.floor(G[H[core]].mean(1)).astype(int)}

    def kind(v):
        p = np.round(G[v]).astype(int)
        n = sum((p[0] - i, p[1] - j, p[2] - k) in cells for i in (0, 1) for j in (0, 1) for k in (0, 1))
        return n

    def thickness(cell):
        out = []
        for ax in range(3):
            n = 1
            for step in (1, -1):
                c = list(cell)
                while True:
                    c[ax] += step
                    if tuple(c) in cells:
                        n += 1
                    else:
                        break
            out.append(n)
        return out

    def quad_angles(q):
        """Corner angles (degrees) of a boundary quad on the input: near 180 = a collapsed quad,
        which bounds the scaled Jacobian of its hex by sin(angle)."""
        out = []
        for i in range(4):
            u, w = V[q[(i + 1) % 4]] - V[q[i]], V[q[(i + 3) % 4]] - V[q[i]]
            out.append(round(float(np.degrees(np.arccos(np.clip(u @ w / np.linalg.norm(u) / np.linalg.norm(w), -1, 1)))), 1))
        return out

    quads_of_vertex = {}
    for qi, q in enumerate(Q):
        for v in q:
            quads_of_vertex.setdefault(int(v), []).append(qi)
    order = np.argsort(sj)
    worst = []
    for h in order[:a.worst]:
        cell = tuple(np.floor(G[H[h]].mean(0)).astype(int))
        bverts = [v for v in H[h] if on_boundary[v]]
        kinds = Counter(KIND[kind(v)] for v in bverts)
        worst.append({"hex": int(h), "sj": round(float(sj[h]), 4), "padding": bool(padding[h]),
                      "boundary_vertices": len(bverts), "features": dict(kinds),
                      "thickness_cells_xyz": thickness(cell), "grid_cell": list(map(int, cell)),
                      "boundary_quad_angles_deg": [quad_angles(Q[qi]) for qi in sorted({qi for v in H[h] for qi in quads_of_vertex.get(int(v), [])})
                                                   if set(Q[qi]) <= set(H[h])],
                      "position": [round(float(x), 4) for x in V[H[h]].mean(0)]})
    below = {t: int((sj < t).sum()) for t in (0.2, 0.3, 0.4)}
    below_padding = {t: int((sj[padding] < t).sum()) for t in (0.2, 0.3, 0.4)}

    # Hausdorff maxima.
    BF = np.vstack([Q[:, [0, 1, 2]], Q[:, [0, 2, 3]]])
    hs = samples(V, BF, 4)
    ss = samples(SV, SF, 4)
    dh = distance(hs, SV, SF)
    ds = distance(ss, V, BF)
    bv = np.unique(Q.ravel())
    tree = cKDTree(V[bv])
    # Input dihedral angles per vertex (max over incident edges).
    fn = np.cross(SV[SF[:, 1]] - SV[SF[:, 0]], SV[SF[:, 2]] - SV[SF[:, 0]])
    fn /= np.linalg.norm(fn, axis=1, keepdims=True)
    edges = {}
    for f, tri in enumerate(SF):
        for k in range(3):
            e = tuple(sorted((tri[k], tri[(k + 1) % 3])))
            edges.setdefault(e, []).append(f)
    vertex_angle = np.zeros(len(SV))
    for e, fs in edges.items():
        if len(fs) == 2:
            ang = np.degrees(np.arccos(np.clip(fn[fs[0]] @ fn[fs[1]], -1, 1)))
            vertex_angle[list(e)] = np.maximum(vertex_angle[list(e)], ang)
    stree = cKDTree(SV)

    def where(p):
        _, i = tree.query(p)
        _, s = stree.query(p)
        return {"position": [round(float(x), 4) for x in p], "nearest_hex_vertex_feature": KIND[kind(bv[i])],
                "input_max_dihedral_deg_near": round(float(vertex_angle[s]), 1)}

    top = lambda d, pts: [dict(where(pts[i]), pct=round(100 * float(d[i]) / diag, 3)) for i in np.argsort(-d)[:3]]
    print(json.dumps({"hexes": len(H), "padding_hexes": int(padding.sum()), "sj_min": float(sj.min()),
                      "below": below, "padding_below": below_padding, "worst": worst,
                      "hex_to_surface_pct": 100 * float(dh.max()) / diag, "surface_to_hex_pct": 100 * float(ds.max()) / diag,
                      "hex_to_surface_top": top(dh, hs), "surface_to_hex_top": top(ds, ss)}, indent=1))


if __name__ == "__main__":
    main()
