# How the methods behave as the number of points grows: N = 3 .. 128 on
# SO(3), two spreads. Shows the paper's moved end point (interp_err_last of
# sa-c2) growing with N, and sa-c1 mapping ever farther points into every
# tangent space (data_diameter vs N sigma).
base: base/random-walk.yaml
name: sweep-N
description: Random walks on SO(3), N from 3 to 128, sigma 0.25 and 0.5, 10 seeds.
grid:
  N: [3, 4, 5, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128]
  sigma: [0.25, 0.5]
smoke:
  N: [3, 16]
  sigma: [0.5]
