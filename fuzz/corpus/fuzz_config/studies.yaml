name: fuzz-studies
methods: [sa-c1, popiel-noakes, rotation-spline]
studies:
  - name: fig1
    generator: paper-fig1
  - name: smooth
    generator: {kind: smooth, speed: 1.5, bend: 0.5, span: 4}
    grid:
      n: [2, 3]
      h: {from: 1, to: 0.125, factor: 0.5}
      seeds: 1
    smoke: {h: [1]}
  - name: walk
    description: a short walk
    generator: random-walk
    grid: {n: 3, N: [3, 5], sigma: [0.1, 2.5], seeds: 3}
