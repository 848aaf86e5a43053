# The stress sweep: every method on every space, random walks up to
# sigma = 3 (past the cut locus of SO(n) at pi, of S^2 at pi and of Gr(4,2)
# at pi/2) and N up to 64. It checks robustness, not accuracy: no NaN or Inf
# in any `ok` row, every other row a typed status with a message, no crash
# (scripts/check_stress.py checks a table for exactly that).
#   riembez run configs/stress.yaml --jobs 2   -> results/stress/
# Budget: at most 30 minutes on 2 cores (README, "Stress sweep").
#
# SPD(3) and H^2 are not in the list: on these spaces without a cut locus
# the forward recursions (popiel-noakes, sa-c2, sa-c2-printed) drive the
# control points far out while staying finite, and the metrics of such a
# curve take from seconds to minutes per cell (the msa quadrature bisects to
# its depth limit, 2^12 Gauss rules per piece, each jet through the Taylor2
# SPD log or the hyperbolic exp and log), so one grid with them at sigma up
# to 3 does not fit the budget. S^2 and Gr(4,2) stand for the other spaces.
base: base/defaults.yaml
name: stress
description: >-
  Robustness: every method on SO(3), SO(4), S^2 and Gr(4,2),
  random walks with sigma 0.25 to 3 (past the cut locus) and N 4 to 64.
manifold: [SO(3), SO(4), S^2, "Gr(4,2)"]
# eval_ns is left out: timing evaluations is not what this sweep checks.
metrics: [interp_err_max, interp_err_last, c1_defect_max, c2_defect_max, c2_defect_rel, msa, msa_ratio,
          truth_err_max, moved_dist_max, construct_s]
studies:
  - name: short
    description: many short walks, every spread
    generator: {kind: random-walk, random_start: true}
    grid:
      N: [4, 8, 16]
      sigma: [0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
      seeds: 10
    smoke: {N: [4], sigma: [3.0], seeds: [1]}
  - name: long
    description: longer walks, past the cut locus
    # N <= 64 and sigma 3 only: one SO(4) cell with N = 64 at sigma 0.5 or
    # 1.5, or with N = 128 at sigma 3, takes over 12 minutes (the msa
    # quadrature of the forward recursions' curves bisects to its depth
    # limit, each jet through the generic SO(4) log), and the manifold axis
    # is shared by the studies, so N = 128 and 256 would bring those cells.
    generator: {kind: random-walk, random_start: true}
    grid:
      N: [32, 64]
      sigma: [3.0]
      seeds: 1
    smoke: {N: [64], sigma: [3.0]}
