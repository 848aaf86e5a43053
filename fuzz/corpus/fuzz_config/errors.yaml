name: "bad name!"
methods: [sa-c1, no-such-method]
generator: {kind: random-walk, random_start: maybe}
grid:
  N: {from: 4, to: 2, step: 1}
  sigma: {from: 1, to: 4, factor: 1}
  seeds: -3
unknown_key: 1
