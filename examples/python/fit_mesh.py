"""Fits a mesh with the Python module to a tolerance and writes a STEP file.

Usage: PYTHONPATH=build/python python3 examples/python/fit_mesh.py "$(scripts/corpus-dir)/elephant.off" elephant.step
"""
import sys

import meshfit
import numpy as np

mesh = meshfit.read_mesh(sys.argv[1])
net = meshfit.fit(mesh.vertices, mesh.faces, tolerance=5e-3)  # 0.5 % of the bounding-box diagonal
net.write(sys.argv[2])

r = net.report
n = r["control_points"]
print(f"{r['patches']} patches of {n}x{n} control points (net.control_points: {net.control_points.shape}), "
      f"max deviation {r['deviation']['max_relative']:.2%} of the diagonal, written {sys.argv[2]}")
# The middle of every patch, and its normal there.
middles = np.array([net.evaluate(p, 0.5, 0.5, normals=True) for p in range(net.patches)])
print("patch middles:", middles.shape, "first at", middles[0, 0], "normal", middles[0, 1])
