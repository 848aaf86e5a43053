name: fuzz-full
description: every top-level key
manifold: SO
methods:
  - sa-c1
  - name: sa-c2
    label: sa-c2-default
    options: {}
  - name: msa-ceres
    options: {max_iterations: "20"}
generator:
  kind: random-walk
  random_start: true
grid:
  n: [3, 4]
  N: {from: 4, to: 64, factor: 2}
  sigma: {from: 0.25, to: 1.0, step: 0.25}
  seeds: [3, 17]
smoke:
  n: [3]
  N: [4]
metrics: [interp_err_max, interp_err_last, c2_defect_max, msa]
metric_options: {eval_samples: 200, truth_per_piece: 16, msa_rel_tol: 1e-9}
output: results/fõzz-full
