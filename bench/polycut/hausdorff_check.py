#!/usr/bin/python3
"""Two-sided Hausdorff distance between a hex mesh's boundary and a triangle mesh, dense sampling.

Independent of polyskel's C++ (hex_quality.cpp): every boundary quad (faces used by one hex) is
split into two triangles; both surfaces are sampled at n x n barycentric points per triangle
and each sample's exact distance to the other surface is taken (closest point on the k triangles
with nearest centroids, the shared checker's routine). Prints JSON: hex_to_surface_max,
surface_to_hex_max, hausdorff (their max), all / bounding-box diagonal of the triangle mesh.
Also the shared checker's surface->hex figure, input *vertex* to nearest hex boundary *vertex*,
for comparison (an upper bound that grows with the quad size).
Usage: hausdorff_check.py HEX.mesh MESH [--samples N]   (needs ../shared/tools for the readers)
"""
import argparse, json, os, sys
from collections import Counter

import numpy as np
from scipy.spatial import cKDTree

here = os.path.dirname(os.path.abspath(__file__))
tools = os.environ.get("POLYSKEL_SHARED_TOOLS", os.path.join(here, "..", "..", "..", "shared", "tools"))
sys.path.insert(0, tools)
from hex_quality import read_medit, closest_on_triangles  # noqa: E402
from polycube_check import load_mesh  # noqa: E402

FACES = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]


def boundary_quads(H):
    """Faces used by one hex, as the hex orders them (outward)."""
    count, first = Counter(), {}
    for f in FACES:
        for q in H[:, f]:
            key = tuple(sorted(q))
            count[key] += 1
            first[key] = q
    return np.array([first[k] for k, c in count.items() if c == 1])


def boundary_triangles(H):
    quads = boundary_quads(H)
    return np.vstack([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])


def samples(V, F, n):
    w = [(i / n, j / n) for i in range(n + 1) for j in range(n + 1 - i)]
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.vstack([A + u * (B - A) + v * (C - A) for u, v in w])


def distance(Q, V, F, k=24):
    centroids = V[F].mean(1)
    k = min(k, len(F))
    _, nn = cKDTree(centroids).query(Q, k=k)
    nn = nn.reshape(len(Q), -1)
    best = np.full(len(Q), np.inf)
    for j in range(nn.shape[1]):
        t = F[nn[:, j]]
        X = closest_on_triangles(Q, V[t[:, 0]], V[t[:, 1]], V[t[:, 2]])
        best = np.minimum(best, np.linalg.norm(X - Q, axis=1))
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("hexmesh")
    ap.add_argument("mesh")
    ap.add_argument("--samples", type=int, default=4, help="subdivisions per triangle edge")
    a = ap.parse_args()
    HV, H = read_medit(a.hexmesh)
    SV, SF = load_mesh(a.mesh)[:2]
    SV, SF = np.asarray(SV, float), np.asarray(SF, int)
    BF = boundary_triangles(H)
    diag = float(np.linalg.norm(SV.max(0) - SV.min(0)))
    hex_to_surface = distance(samples(HV, BF, a.samples), SV, SF).max() / diag
    surface_to_hex = distance(samples(SV, SF, a.samples), HV, BF).max() / diag
    bverts = np.unique(BF.ravel())
    vertex_to_vertex = cKDTree(HV[bverts]).query(SV)[0].max() / diag
    print(json.dumps({"hex_to_surface_max": hex_to_surface, "surface_to_hex_max": surface_to_hex,
                      "hausdorff": max(hex_to_surface, surface_to_hex),
                      "checker_surface_vertex_to_hex_vertex_max": vertex_to_vertex}))


if __name__ == "__main__":
    main()
