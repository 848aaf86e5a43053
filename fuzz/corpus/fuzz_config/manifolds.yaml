name: fuzz-manifolds
manifold: [S^2, S^3, SPD(3), "Gr(4,2)", H^2, SO(3), R^3]
methods: [sa-c1, sa-c1-local, sa-c2-exact, riemannian-cubic]
generator:
  kind: random-walk
  random_start: false
grid:
  N: [8, 32]
  sigma: [0.1, 1.5]
  seeds: 3
smoke:
  N: [4]
