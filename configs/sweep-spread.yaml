# How the methods behave as the data spread out: sigma = 0.05 .. 2.5 (the
# distance between consecutive points; pi is the cut locus) on SO(3).
base: base/random-walk.yaml
name: sweep-spread
description: Random walks on SO(3), sigma from 0.05 to 2.5, N = 8 and 32, 10 seeds.
grid:
  N: [8, 32]
  sigma: [0.05, 0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5]
smoke:
  N: [8]
  sigma: [0.05, 2.5]
