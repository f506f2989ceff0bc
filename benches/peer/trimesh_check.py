"""The peer of `printready check` in issue 22's comparison: trimesh loads the file, splits it into
bodies, computes the centre of mass and the convex hull, and cuts 100 sections along the height.
A fraction of what printready checks; run as a whole process, as printready is."""

import sys

import numpy as np
import trimesh

mesh = trimesh.load(sys.argv[1], force="mesh", process=True)
bodies = mesh.split(only_watertight=False)
centre = mesh.center_mass
hull = mesh.convex_hull
low, high = mesh.bounds[:, 1]
heights = np.linspace(low, high, 102)[1:-1] - low
sections = mesh.section_multiplane(plane_origin=[0, low, 0], plane_normal=[0, 1, 0], heights=heights)
print(len(bodies), centre, len(hull.faces), sum(s is not None for s in sections))
