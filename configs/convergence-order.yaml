# Observed order of convergence: samples at step h of the known smooth
# curve R(t) = exp(t A) exp(t^2 B) on [0, span], h halving 6 times on SO(3)
# (N = span / h = 4 .. 256), and 3 times on SO(2) (flat) and SO(4) (N <= 32:
# on SO(4) a cell with N >= 64 costs minutes in the metrics). Off SO(n) the
# smooth curve is Exp_o(A sin t + B t^2) at the base point o: on S^2 and
# SPD(3) h halves 6 times as on SO(3) (measured on one core: the whole S^2
# study takes seconds, the SPD(3) one about a minute, most of it in the
# blown-up curves of the forward recursions). orders.csv holds the
# least-squares slope of log(truth_err_max) against log(h) per method and
# space.
base: base/defaults.yaml
name: convergence-order
description: >-
  Smooth curve exp(t A) exp(t^2 B) (Exp_o(A sin t + B t^2) off SO(n)) sampled
  at step h on [0, 2]: SO(3), S^2 and SPD(3) with h = 0.5 .. 0.0078125, SO(2)
  and SO(4) with h = 0.5 .. 0.0625, 3 seeds.
studies:
  - name: SO3
    generator: &smooth
      kind: smooth
      span: 2.0     # the sampled interval [0, 2]; N = span / h
      speed: 1.0    # |A|_F
      bend: 0.5     # |B|_F
    grid:
      n: [3]
      h: {from: 0.5, to: 0.0078125, factor: 0.5}
      seeds: 3
    smoke: {h: [0.5, 0.25]}
  - name: SO2-SO4
    generator: *smooth
    grid:
      n: [2, 4]
      h: {from: 0.5, to: 0.0625, factor: 0.5}
      seeds: 3
    smoke: {h: [0.5, 0.25], n: [4]}
  - name: S2-SPD3
    manifold: [S^2, SPD(3)]   # this study's own manifold axis (the others: SO sized by n)
    generator: *smooth
    grid:
      h: {from: 0.5, to: 0.0078125, factor: 0.5}
      seeds: 3
    smoke: {h: [0.5]}   # N = 4; from N = 8 the SPD(3) recursions fail (definiteness lost), not a smoke matter
