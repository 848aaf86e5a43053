#!/usr/bin/python3
"""Writes configs/data/paper-fig1.csv: the four rotations of the paper's Fig. 1.

The paper shows a 12-sided die at times 1, 5, 9, 13 but does not print the
rotations. Our choice, in the figure's spirit (a die tumbling about changing
axes, every pair of rotations well inside the cut locus so that Theorem 1's
"sufficiently close" hypothesis holds): R(t) = exp(hat(w)) with rotation
vectors w (radians)
    t = 1:  (0, 0, 0)          the identity
    t = 5:  (0, 0, 1.2)        a turn about z
    t = 9:  (1.0, 0.3, 1.2)    tipped over about a tilted axis
    t = 13: (0.9, 1.1, 0.2)
All pairwise rotation angles are below 2.3 rad < pi.
"""
import argparse
import os

import numpy as np

ROTATION_VECTORS = {1: (0.0, 0.0, 0.0), 5: (0.0, 0.0, 1.2), 9: (1.0, 0.3, 1.2), 13: (0.9, 1.1, 0.2)}


def rodrigues(w):
    w = np.asarray(w, dtype=float)
    t = np.linalg.norm(w)
    if t == 0.0:
        return np.eye(3)
    k = w / t
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * (K @ K)


def main(argv=None):
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output", default=os.path.join(here, "configs", "data", "paper-fig1.csv"))
    args = parser.parse_args(argv)
    rows = ["t," + ",".join(f"m{i}{j}" for i in range(1, 4) for j in range(1, 4))]
    for t, w in ROTATION_VECTORS.items():
        R = rodrigues(w)
        rows.append(",".join([f"{t:.17g}"] + [f"{x:.17g}" for x in R.reshape(-1)]))
    with open(args.output, "w") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
