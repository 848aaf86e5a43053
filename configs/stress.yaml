# The stress sweep: every method on every space, random walks up to
# sigma = 3 (past the cut locus of SO(n) at pi, of S^2 at pi and of Gr(4,2)
# at pi/2) and N up to 256. It checks robustness, not accuracy: no NaN or Inf
# in any `ok` row, every other row a typed status with a message, no crash
# (scripts/check_stress.py checks a table for exactly that).
#   riembez run configs/stress.yaml --jobs 2   -> results/stress/
# Budget: about 15 minutes on 2 cores (README, "Stress sweep").
#
# SPD(3) and H^2 have a study of their own (spd-h2), with fewer seeds and
# spreads than the compact spaces: on these spaces without a cut locus the
# forward recursions (popiel-noakes, sa-c2, sa-c2-printed) drive the control
# points far out, and the metrics of a far-out curve are slow (the msa
# quadrature bisects; each jet goes through the Taylor2 SPD log or the
# hyperbolic exp and log): one SPD(3) cell at N = 16, sigma = 3 takes about
# 100 CPU-seconds (msa-ceres 50 s, sa-c2-exact and sa-c1's metrics 15-20 s
# each), against well under a second at sigma <= 1. On H^2 a walk of
# N * sigma beyond about 20 leaves the range where the hyperboloid model is
# accurate in doubles (coordinates of size e^r, so the Minkowski products of
# log and of the tangent projection lose eps e^(2r)): at sigma 2 to 3 and
# N = 16 those cells end in typed errors (the msa refuses the curve, or the
# generated points are not finite), which is what this sweep checks, and
# they are quick.
# The long walks: N = 32 and 64 at sigma 3 on the compact spaces (long), and
# N = 128 and 256 at sigma 0.25 on SPD(3) and H^2 (longest).
base: base/defaults.yaml
name: stress
description: >-
  Robustness: every method on SO(3), SO(4), S^2, Gr(4,2), SPD(3) and H^2,
  random walks with sigma 0.25 to 3 (past the cut locus) and N 4 to 256.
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
      # 10 seeds: 840 of the grid's 900 cells, so that the sweep has at
      # least 10^4 rows (900 cells x 12 methods = 10800).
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
    # N = 32: at 64 this study's four cells were 95% of the smoke grid's
    # time (msa-ceres on SO(4), Gr(4,2) and S^2 at sigma 3).
    smoke: {N: [32], sigma: [3.0]}
  - name: spd-h2
    description: short walks on the spaces without a cut locus
    manifold: [SPD(3), H^2]
    generator: {kind: random-walk, random_start: true}
    grid:
      N: [4, 8, 16]
      sigma: [0.25, 1.0, 2.0, 3.0]
      seeds: 2
    # At sigma 0.25: at larger spreads the forward recursions fail with
    # errors other than the cut locus on these spaces, which the smoke test
    # of the shipped configs does not accept.
    smoke: {N: [4], sigma: [0.25], seeds: [1]}
  - name: longest
    description: the longest walks, at a small spread
    # sigma 0.25 only: SPD(3) at sigma 3 takes minutes per cell already at
    # N = 16 (above), and H^2 walks of that spread are not representable.
    # SPD(3) and H^2 only, so that the smoke grids stay within 12 cells
    # (tests/test_sweep.cpp); the compact spaces go to N = 64 (long).
    manifold: [SPD(3), H^2]
    generator: {kind: random-walk, random_start: true}
    grid:
      N: [128, 256]
      sigma: [0.25]
      seeds: 1
    smoke: {N: [4], sigma: [0.25], seeds: [2]}
