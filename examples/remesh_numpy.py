#!/usr/bin/python3
"""Reads a mesh with meshio, remeshes it with evenmesh so that every edge lies within 0.8 and 1.2 times the
input's mean edge length, and writes it back with meshio.

    python3 examples/remesh_numpy.py [input] [output]   (default: data/bunny.ply -> bunny-remeshed.ply)
"""

import pathlib
import sys

import meshio
import numpy as np

import evenmesh

here = pathlib.Path(__file__).resolve().parent
source = sys.argv[1] if len(sys.argv) > 1 else str(here.parent / "data" / "bunny.ply")
target = sys.argv[2] if len(sys.argv) > 2 else "bunny-remeshed.ply"

mesh = meshio.read(source)
V = np.ascontiguousarray(mesh.points, dtype=np.float64)
F = np.ascontiguousarray(mesh.cells_dict["triangle"], dtype=np.int32)


def progress(event):
    if event["stage"] == "iteration":
        print(f"\riteration {event['iteration']}/{event['iterations']}: {event['vertices']} vertices, "
              f"{event['bad_edges']} edges outside", end="", file=sys.stderr)


V2, F2, report = evenmesh.remesh(V, F, emin=0.8, emax=1.2, relative_to="mean-edge", progress=progress)
print(file=sys.stderr)
meshio.write(target, meshio.Mesh(V2, [("triangle", F2)]))
lo, hi = report["interval"]["emin"], report["interval"]["emax"]
print(f"{source}: {len(F)} faces -> {target}: {len(F2)} faces, every edge in [{lo:.6g}, {hi:.6g}]: "
      f"{report['contract_met']} ({report['out_of_interval_count']} outside), valence 6: "
      f"{report['output'].get('valence6_percent', float('nan')):.1f} %")
