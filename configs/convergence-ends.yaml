# Convergence orders by end condition: the paper's quadratic end segments
# against natural (all-cubic, zero end acceleration) ends, for the exact C2
# curve and for Algorithm 1's C1 curve, on samples at step h of the known
# smooth curves of convergence-order.yaml (exp(t A) exp(t^2 B) on SO(3),
# Exp_o(A sin t + B t^2) on S^2), h halving 6 times (N = 4 .. 256).
# orders.csv holds two slopes per method: `order` of truth_err_max (the
# whole span, ends included) and `order_interior` of truth_err_interior
# (the middle half of the span, away from the ends). The smooth curves'
# end accelerations are not zero, so natural ends are wrong there by
# O(h^2) whatever the order inside.
base: base/defaults.yaml
name: convergence-ends
description: >-
  sa-c2-exact and sa-c1 with paper and natural ends on samples at step h =
  0.5 .. 0.0078125 of a smooth curve on [0, 2] (SO(3) and S^2), 3 seeds;
  order over the whole span and away from the ends.
methods:
  - name: sa-c2-exact
    label: sa-c2-exact-paper
    ends: paper
  - name: sa-c2-exact
    label: sa-c2-exact-natural
    ends: natural
  - name: sa-c1
    label: sa-c1-paper
    ends: paper
  - name: sa-c1
    label: sa-c1-natural
    ends: natural
manifold: [SO(3), S^2]
metric_options:
  eval_samples: 0
generator:
  kind: smooth
  span: 2.0
  speed: 1.0
  bend: 0.5
grid:
  h: {from: 0.5, to: 0.0078125, factor: 0.5}
  seeds: 3
smoke:
  h: [0.5, 0.25]
  seeds: [1]
