# End conditions: the exact C2 curve with the paper's quadratic end segments
# against natural, all-cubic ends, both measured against the riemannian-cubic
# yardstick (a discretised minimiser of the acceleration energy with natural
# ends): msa_ratio = msa / msa of riemannian-cubic on the same data.
name: sweep-ends
description: sa-c2-exact with paper and natural ends against riemannian-cubic; random walks on SO(3) and S^2; N = 8, 16, 32; sigma 0.2 and 0.6; 3 seeds.
methods:
  - name: sa-c2-exact
    label: sa-c2-exact-paper
    ends: paper
  - name: sa-c2-exact
    label: sa-c2-exact-natural
    ends: natural
  - riemannian-cubic
manifold: [SO(3), S^2]
generator:
  kind: random-walk
  random_start: false
grid:
  N: [8, 16, 32]
  sigma: [0.2, 0.6]
  seeds: 3
smoke:
  N: [4]
  sigma: [0.5]
  seeds: [1]
metric_options:
  eval_samples: 0
