#!/usr/bin/env python3
"""Quick look at a skeleton: three orthographic views (PCA axes) of the mesh vertices (grey)
with the skeleton edges (red), nodes of degree 1 (blue) and >= 3 (green).
Usage: skel_picture.py SKEL MESH OUT.png   (numpy + PIL; development aid, not part of the build)"""
import sys
import numpy as np
from PIL import Image, ImageDraw
sys.path.insert(0, '/work/shared/tools')
import skel_eval as se

g = se.read_graph(sys.argv[1])
V, F = se.read_mesh(sys.argv[2]) if not sys.argv[2].endswith('.xyz') else (np.loadtxt(sys.argv[2])[:, :3], None)
c = V.mean(0)
_, _, Vt = np.linalg.svd(V - c, full_matrices=False)
axes = Vt  # rows: greatest, middle, least
size = int(sys.argv[4]) if len(sys.argv) > 4 else 420
views = [(0, 1), (0, 2), (1, 2)][:int(sys.argv[5]) if len(sys.argv) > 5 else 3]
img = Image.new('RGB', (size * len(views), size), 'white')
d = ImageDraw.Draw(img)
P = (V - c) @ axes.T
S = (g.V - c) @ axes.T
ext = np.abs(P).max() * 1.05
deg = np.zeros(len(g.V), int)
for a, b in g.E:
    deg[a] += 1; deg[b] += 1
for k, (i, j) in enumerate(views):
    ox = k * size
    f = lambda q: (ox + size / 2 + q[i] / ext * size / 2, size / 2 - q[j] / ext * size / 2)
    for q in P[:: max(1, len(P) // 20000)]:
        x, y = f(q); d.point((x, y), fill=(200, 200, 200))
    for a, b in g.E:
        d.line([f(S[a]), f(S[b])], fill=(220, 0, 0), width=2)
    for n in range(len(S)):
        if deg[n] == 1 or deg[n] >= 3:
            x, y = f(S[n]); col = (0, 0, 255) if deg[n] == 1 else (0, 160, 0)
            d.ellipse([x - 3, y - 3, x + 3, y + 3], fill=col)
img.save(sys.argv[3])
