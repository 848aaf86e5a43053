base: base/defaults.yaml
name: fuzz-base
generator: random-walk
grid: {N: [4], sigma: [0.5]}
