name: fuzz-alias
methods: &m [sa-c1, sa-c2]
generator: random-walk
grid: &g
  N: &n [4, 8]
  sigma: [0.5]
smoke: *g
a: &a [*n, *n, *n, *n]
b: &b [*a, *a, *a, *a]
