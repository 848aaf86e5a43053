# Irregular times: each construction in physical time against the same
# method built on unit knots and mapped segment by segment onto the data's
# times (option parametrisation: unit, as uniform-knot interpolators are
# used on irregular data), on SO(3) and S^2 random walks whose sampling
# times are jittered, have gaps (every fifth step longer) or grow
# geometrically. The C1 and C2 defects and msa are measured in physical
# time (d/dt, D_t d/dt); msa_ratio divides by riemannian-cubic's, the
# discretised natural cubic on each segment's own grid step. The study names give the spacing and its amount;
# the step ratio of a cell is in the spacing's definition
# (lib/include/riembez/experiments/generators.hpp).
name: sweep-times
description: Physical-time constructions against the unit-knot reparametrisation on SO(3) and S^2 random walks with jittered, gapped and geometric times; N = 16 and 32; sigma 0.3; 3 seeds.
methods:
  - sa-c1
  - name: sa-c1
    label: sa-c1-unit
    options: {parametrisation: unit}
  - sa-c2-exact
  - name: sa-c2-exact
    label: sa-c2-exact-unit
    options: {parametrisation: unit}
  - name: sa-c2-exact
    label: sa-c2-exact-natural
    ends: natural
  - msa-ceres
  - sa-c2
  - sa-c2-shoot
  - popiel-noakes
  - riemannian-cubic
  - rotation-spline
  - shoemake
  - squad
  - name: squad
    label: squad-unit
    options: {parametrisation: unit}
manifold: [SO(3), S^2]
metric_options:
  eval_samples: 0
studies:
  - name: jitter-0.5
    generator: {kind: random-walk, times: {spacing: jitter, amount: 0.5}}
    grid: &grid {N: [16, 32], sigma: [0.3], seeds: 3}
    smoke: &smoke {N: [8], seeds: [1]}
  - name: jitter-0.9
    generator: {kind: random-walk, times: {spacing: jitter, amount: 0.9}}
    grid: *grid
    smoke: *smoke
  - name: gaps-4
    generator: {kind: random-walk, times: {spacing: gaps, amount: 4}}
    grid: *grid
    smoke: *smoke
  - name: gaps-20
    generator: {kind: random-walk, times: {spacing: gaps, amount: 20}}
    grid: *grid
    smoke: *smoke
  - name: geometric-1.2
    generator: {kind: random-walk, times: {spacing: geometric, amount: 1.2}}
    grid: *grid
    smoke: *smoke
