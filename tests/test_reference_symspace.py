#!/usr/bin/python3
"""riembez against the independent Python reference (scripts/reference/symref.py,
written without reading the C++): sa-c1, sa-c1-local and sa-c2-exact (the
exact C2 curve) on S^2 and SPD(3) random walks must give the same curve to
1e-9 at every sample, knots and points between them. Usage: test_reference_symspace.py RIEMBEZ_CLI SOURCE_DIR"""
import os
import subprocess
import sys
import tempfile

import numpy as np


def sphere_walk(rng, N, sigma):
    p = np.array([1.0, 0.0, 0.0])
    pts = [p]
    for _ in range(N):
        v = rng.normal(size=3)
        v -= v.dot(p) * p
        v *= sigma / np.linalg.norm(v)
        t = np.linalg.norm(v)
        p = np.cos(t) * p + np.sin(t) / t * v
        p /= np.linalg.norm(p)
        pts.append(p)
    return [q.tolist() for q in pts]


def spd_walk(rng, N, sigma):
    P = np.eye(3)
    pts = [P]
    for _ in range(N):
        L = np.linalg.cholesky(P)
        W = rng.normal(size=(3, 3))
        W = (W + W.T) / 2
        W *= sigma / np.linalg.norm(W)  # unit in the metric at P for V = L W L^T
        w, U = np.linalg.eigh(W)
        P = L @ (U * np.exp(w)) @ U.T @ L.T
        P = (P + P.T) / 2
        pts.append(P)
    return [q.reshape(-1).tolist() for q in pts]


def read_curve(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [list(map(float, line.split(","))) for line in f if line.strip()]
    return header, np.array(rows)


def main():
    cli, src = sys.argv[1], sys.argv[2]
    ref = os.path.join(src, "scripts", "reference", "symref.py")
    rng = np.random.default_rng(20261215)
    cases = []
    for N, sigma in [(4, 0.4), (9, 0.7), (12, 0.3)]:
        cases.append(("S^2", sphere_walk(rng, N, sigma)))
        cases.append(("SPD(3)", spd_walk(rng, N, sigma)))
    worst = 0.0
    ran = 0
    with tempfile.TemporaryDirectory() as tmp:
        for k, (spec, pts) in enumerate(cases):
            data = os.path.join(tmp, f"data{k}.csv")
            with open(data, "w") as f:
                for p in pts:
                    f.write(",".join("%.17g" % x for x in p) + "\n")
            N = len(pts) - 1
            K = 20 * N + 1
            refs = {}
            for ref_method in ["sa-c1", "sa-c2-exact"]:
                path = os.path.join(tmp, f"ref{k}{ref_method}.csv")
                subprocess.run([ref, "--manifold", spec, "--method", ref_method, "--input", data, "--samples", str(K),
                                "--output", path], check=True)
                refs[ref_method] = read_curve(path)
            for method in ["sa-c1", "sa-c1-local", "sa-c2-exact"]:
                href, cref = refs["sa-c2-exact" if method == "sa-c2-exact" else "sa-c1"]
                out = os.path.join(tmp, f"cpp{k}{method}.csv")
                subprocess.run([cli, "interpolate", "--manifold", spec, "--method", method, "--input", data,
                                "--samples", str(K), "--output", out], check=True)
                h, c = read_curve(out)
                assert h == href, (h, href)
                assert c.shape == cref.shape, (c.shape, cref.shape)
                err = np.abs(c - cref).max()
                worst = max(worst, err)
                ran += 1
                print(f"{spec} N={N} {method}: max |C++ - reference| = {err:.2e}")
                if not err <= 1e-9:
                    print("FAIL: above 1e-9")
                    return 1
    if ran != 18:
        print(f"FAIL: {ran} comparisons ran, expected 18")
        return 1
    print(f"all {ran} comparisons within 1e-9 (worst {worst:.2e})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
