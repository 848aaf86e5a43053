name: fuzz-alias
methods: &m [sa-c1, sa-c2]
generator: random-walk
grid: &g
  N: &n [4, 8]
  sigmamanifold:moke: *g

