name: x
methods: [sa-c1]
generator: random-walk
grid:
  N: [1e9]
  sigma: [nan, .inf, -0.0]
  seeds: {from: 1, to: 1000000000}
