# How the methods behave with the group size: SO(2) (flat: every method
# must reduce to its Euclidean formula) to SO(8).
base: base/random-walk.yaml
name: sweep-n
description: Random walks on SO(n), n from 2 to 8, N = 8 and 32, sigma = 0.5, 5 seeds.
grid:
  n: {from: 2, to: 8}
  N: [8, 32]
  sigma: [0.5]
  seeds: 5   # SO(n >= 4) costs ~10x SO(3) per evaluation (general exp/log)
smoke:
  n: [2, 5]
  N: [8]
