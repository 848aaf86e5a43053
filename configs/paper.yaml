# The main job: reproduce Samir & Adouani (GSI 2019) -- the Fig. 1 case and
# small sweeps over N and over the data spread sigma, every method.
# Budget: under 3 minutes on 2 cores with every method of base/defaults.yaml.
#   riembez run configs/paper.yaml          -> results/paper/
#   riembez run configs/paper.yaml --smoke  -> a temporary folder
base: base/defaults.yaml
name: paper
description: >-
  Fig. 1 of the paper (four rotations at t = 1, 5, 9, 13) plus random walks
  on SO(3) over N (sigma = 0.5) and over sigma (N = 8), 5 seeds each.
studies:
  - name: fig1
    generator: paper-fig1
  - name: N
    generator: random-walk
    grid:
      n: [3]
      N: [3, 4, 6, 8, 12, 16, 24, 32]
      sigma: [0.5]
      seeds: 5
    smoke: {N: [3, 8]}
  - name: sigma
    generator: random-walk
    grid:
      n: [3]
      N: [8]
      sigma: [0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.5]
      seeds: 5
    smoke: {sigma: [0.1, 2.5]}
