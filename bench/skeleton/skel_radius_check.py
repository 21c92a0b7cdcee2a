#!/usr/bin/env python3
"""Compare skeleton node radii with the distance from each node to the mesh vertices (a proxy
for the true maximal-ball radius on dense meshes). Usage: skel_radius_check.py SKEL MESH"""
import sys
import numpy as np
from scipy.spatial import cKDTree
sys.path.insert(0, '/work/shared/tools')
import skel_eval as se

g = se.read_graph(sys.argv[1])
V, F = se.read_mesh(sys.argv[2])
diag = np.linalg.norm(V.max(0) - V.min(0))
d, _ = cKDTree(V).query(g.V)
r = g.R if g.R is not None else np.zeros(len(g.V))
ratio = r / np.maximum(d, 1e-12)
print('nodes', len(g.V), 'diag', diag)
print('dist/diag   pct 10/50/90:', np.percentile(d / diag, [10, 50, 90]))
print('radius/diag pct 10/50/90:', np.percentile(r / diag, [10, 50, 90]))
print('radius/dist pct 10/50/90:', np.percentile(ratio, [10, 50, 90]))
