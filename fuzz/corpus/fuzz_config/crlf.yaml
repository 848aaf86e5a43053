name: x
methods: [sa-c1]
generator: random-walk
grid: {N: [4], sigma: 0.5}
