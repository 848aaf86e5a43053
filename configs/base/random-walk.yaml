# Random-walk sweeps on SO(3): R_{k+1} = R_k exp(sigma U_k), |U_k| = 1, so
# consecutive points are exactly sigma apart (DESIGN.md "Data generators").
# The sweep-* configs override the axis they sweep.
base: defaults.yaml
generator:
  kind: random-walk
  random_start: false   # R_0 = I
grid:
  n: [3]
  seeds: 10
smoke:
  seeds: [1]
