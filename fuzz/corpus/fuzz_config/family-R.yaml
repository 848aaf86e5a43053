name: fuzz-family
manifold: R
methods: [sa-c1]
generator: {kind: smooth, speed: 1, bend: 1}
grid:
  n: [1, 2, 5]
  N: [4]
  h: [0.5, 0.25]
