name: fuzz-minimal
methods: [sa-c1, sa-c2]
generator: random-walk
grid:
  N: [4, 8]
  sigma: [0.5]
  seeds: 2
