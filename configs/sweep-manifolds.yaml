# Beyond SO(n): the same random-walk sweep on every symmetric space of the
# type list (SO(3) for comparison). Consecutive points are exactly sigma
# apart in each space's own metric; pi is the cut locus of S^d, pi/2 that
# of Gr(4,2); SPD(3) and H^2 have none.
base: base/defaults.yaml
name: sweep-manifolds
description: Random walks on S^2, S^3, SPD(3), Gr(4,2), H^2 and SO(3); N = 8, 32, 128; sigma 0.1 to 1.5; 3 seeds.
manifold: [S^2, S^3, SPD(3), "Gr(4,2)", H^2, SO(3)]   # quote specs with a comma
generator:
  kind: random-walk
  random_start: false   # the base point of each space
grid:
  N: [8, 32, 128]
  sigma: [0.1, 0.5, 1.0, 1.5]
  seeds: 3
smoke:
  N: [4]
  sigma: [0.5]
  seeds: [1]
