#!/usr/bin/python3
"""Writes the seed corpora of the fuzz harnesses (fuzz/corpus/<harness>/).

Valid and invalid inputs for several spaces: the fuzzer mutates from these.
The files are committed; rerun this only to change the seeds.
"""
import argparse
import math
import pathlib

import numpy as np

# The order of the harnesses' space lists (index = low four bits of the option byte).
DATA_SPACES = [None, "SO(2)", "SO(3)", "SO(4)", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2"]
INTERP_SPACES = [None, "SO(3)", "SO(2)", "R^3", "R^2", "S^2", "SPD(3)", "Gr(4,2)", "H^2"]
N_METHODS = 12


def fmt(x):
    return repr(float(x))


def rot(n, rng, scale):
    a = rng.normal(size=(n, n)) * scale
    a = a - a.T
    w, v = np.linalg.eigh(1j * a)  # exp of a skew matrix through its spectrum
    r = (v @ np.diag(np.exp(-1j * w)) @ v.conj().T).real
    return r


def point(space, rng, i):
    s = 0.4 * i
    if space in (None, "SO(3)"):
        return rot(3, rng, 0.3).ravel()
    if space == "SO(2)":
        return np.array([[math.cos(s), -math.sin(s)], [math.sin(s), math.cos(s)]]).ravel()
    if space == "SO(4)":
        return rot(4, rng, 0.3).ravel()
    if space == "R^3":
        return np.array([math.cos(s), math.sin(s), s])
    if space == "R^2":
        return np.array([math.cos(s), s * s])
    if space == "S^2":
        return np.array([math.cos(s), math.sin(s) * 0.6, math.sin(s) * 0.8])
    if space == "SPD(3)":
        b = rng.normal(size=(3, 3)) * 0.3
        return (np.eye(3) + b @ b.T).ravel()
    if space == "Gr(4,2)":
        q, _ = np.linalg.qr(np.eye(4)[:, :2] + rng.normal(size=(4, 2)) * 0.3)
        return q.ravel()
    if space == "H^2":
        x, y = math.sinh(s) * 0.6, math.sinh(s) * 0.8
        return np.array([math.sqrt(1 + x * x + y * y), x, y])
    raise ValueError(space)


def csv(space, n_points, rng, time_column, header):
    rows = []
    for i in range(n_points):
        p = point(space, rng, i)
        f = [fmt(v) for v in p]
        rows.append(",".join(([fmt(1 + 0.5 * i)] if time_column else []) + f))
    if header:
        width = len(rows[0].split(","))
        rows.insert(0, ",".join(["t"] * time_column + [f"c{k}" for k in range(width - time_column)]))
    return "\n".join(rows) + "\n"


INVALID = [
    "",
    "\n\n\n",
    "t,a,b\n1,2\n",
    "1,0,0,0,1,0,0,0,1\n1,0,0,0,1,0,0,0\n",
    "nan,0,0,0,1,0,0,0,1\n",
    "1,0,0,0,1,0,0,0,-1\n1,0,0,0,1,0,0,0,1\n",
    "0,1,0,0,0,1,0,0,0,1\r0,1,0,0,0,1,0,0,0,1\r",
    "1e308,1,0,0,0,1,0,0,0,1\r\n-1e308,1,0,0,0,1,0,0,0,1\r\n",
    "\xef\xbb\xbf1,0,0,0,1,0,0,0,1\n-1,0,0,0,-1,0,0,0,1\n",
    "1,0,0,1\n1,0,0,1\n1,0,0,1\n",
    "+1,0,0,0,1,0,0,0,1\n1, 0 ,0,0,1,0,0,0,1\n0x1,0,0,0,1,0,0,0,1\n",
]


def write(folder, name, data):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parent / "corpus"))
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    rng = np.random.default_rng(12345)

    data_dir = out / "fuzz_data_csv"
    for k, space in enumerate(DATA_SPACES):
        for variant, (tc, hdr, n) in enumerate([(False, False, 4), (True, True, 5)]):
            text = csv(space, n, rng, tc, hdr).encode()
            write(data_dir, f"valid-{k}-{variant}", bytes([k]) + text)
    # quaternions (SO(3) named, or no space), with and without times
    quat = "1,0,0,0\n0.9238795325112867,0.3826834323650898,0,0\n0.7071067811865476,0,0.7071067811865476,0\n"
    write(data_dir, "quat-0", bytes([0x10]) + quat.encode())
    write(data_dir, "quat-1", bytes([0x12]) + ("t,w,x,y,z\n" + "".join(
        f"{i},{r}" for i, r in enumerate(quat.splitlines(True)))).encode())
    write(data_dir, "t0-dt", bytes([0x60]) + csv(None, 3, rng, False, False).encode())
    for k, text in enumerate(INVALID):
        write(data_dir, f"invalid-{k}", bytes([k % len(DATA_SPACES)]) + text.encode("latin-1"))

    interp_dir = out / "fuzz_interpolate"
    for k, space in enumerate(INTERP_SPACES):
        for m in range(N_METHODS):
            if space not in (None, "SO(3)") and m % 3:
                continue  # every method on SO(3), a third of them elsewhere
            text = csv(space, 4 + m % 4, rng, m % 2 == 1, False).encode()
            write(interp_dir, f"valid-{k}-{m}", bytes([m, k]) + text)
    write(interp_dir, "antipodal", bytes([0, 0]) + b"1,0,0,0,1,0,0,0,1\n1,0,0,0,-1,0,0,0,-1\n1,0,0,0,1,0,0,0,1\n")
    for k, text in enumerate(INVALID):
        write(interp_dir, f"invalid-{k}", bytes([k, k % len(INTERP_SPACES)]) + text.encode("latin-1"))


if __name__ == "__main__":
    main()
