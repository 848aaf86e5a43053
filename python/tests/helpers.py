"""Shared pieces of the Python tests: seeded data on any space, and running
the CLI of the same build on the same data (RIEMBEZ_CLI, set by ctest)."""

import csv
import io
import json
import os
import subprocess
import tempfile

import numpy as np

import riembez

CLI = os.environ.get("RIEMBEZ_CLI", "")
SOURCE_DIR = os.environ.get("RIEMBEZ_SOURCE_DIR", "")


def random_walk(spec, N, sigma, seed):
    """N + 1 points, consecutive ones exactly sigma apart: p_{k+1} = Exp_{p_k}(sigma u_k), u_k a random unit
    tangent (the shape of the sweeps' random-walk generator, on any space)."""
    M = riembez.Manifold(spec)
    p = M.random_point(seed)
    points = [p]
    for k in range(N):
        u = M.random_tangent(points[-1], seed * 1000 + k + 1)
        points.append(M.exp(points[-1], sigma * u))
    return np.array(points)


def nonuniform_times(N, seed, t0=0.0):
    """N + 1 increasing times with steps in [0.5, 2] (a step ratio of at most 4)."""
    rng = np.random.default_rng(seed)
    return t0 + np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 2.0, N))])


def write_data_csv(path, points, times=None):
    """The CLI's data CSV: each point row-major, 17 significant digits, the time first when given."""
    flat = np.asarray(points).reshape(len(points), -1)
    with open(path, "w") as f:
        for k, row in enumerate(flat):
            fields = ([repr(float(times[k]))] if times is not None else []) + [repr(float(x)) for x in row]
            f.write(",".join(fields) + "\n")


class CliRun:
    """`riembez interpolate` on points (and times) in a scratch folder; its outputs parsed."""

    def __init__(self, method, points, times=None, manifold=None, options=None, at=None, extrapolate=None,
                 samples=None, extra_args=()):
        if not CLI:
            raise RuntimeError("RIEMBEZ_CLI is not set (ctest sets it to this build's riembez)")
        self._dir = tempfile.TemporaryDirectory(prefix="riembez-pytest-")
        d = self._dir.name
        data = os.path.join(d, "data.csv")
        write_data_csv(data, points, times)
        cmd = [CLI, "interpolate", "--method", method, "--input", data, "--output", os.path.join(d, "curve.csv"),
               "--json", os.path.join(d, "summary.json"), "--derivatives", os.path.join(d, "deriv.csv")]
        if manifold is not None:
            cmd += ["--manifold", manifold]
        for key, value in (options or {}).items():
            cmd += ["--option", f"{key}={value}"]
        if at is not None:
            at_path = os.path.join(d, "at.csv")
            with open(at_path, "w") as f:
                f.write("".join(repr(float(t)) + "\n" for t in at))
            cmd += ["--at", at_path]
        if extrapolate is not None:
            cmd += ["--extrapolate", extrapolate]
        if samples is not None:
            cmd += ["--samples", str(samples)]
        cmd += list(extra_args)
        self.process = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
        if self.process.returncode != 0:
            raise AssertionError(f"{' '.join(cmd)} exited {self.process.returncode}: {self.process.stderr}")
        with open(os.path.join(d, "curve.csv")) as f:
            self.curve_header = f.readline().strip().split(",")
        table = np.loadtxt(os.path.join(d, "curve.csv"), delimiter=",", skiprows=1, ndmin=2)
        self.t = table[:, 0]
        self.values = table[:, 1:]  # row-major points, one per row
        with open(os.path.join(d, "summary.json")) as f:
            self.summary = json.load(f)
        with open(os.path.join(d, "deriv.csv")) as f:
            rows = list(csv.reader(io.StringIO(f.read())))
        self.deriv_header = rows[0]
        self.deriv = rows[1:]
        self._dir.cleanup()

    def derivative_columns(self, names):
        """(times, sides, array) of the named derivative columns, e.g. ["wx", "wy", "wz"]; a prefix such as
        "v_" names every column it starts."""
        if isinstance(names, str):
            names = [n for n in self.deriv_header if n.startswith(names)]
        cols = [self.deriv_header.index(n) for n in names]
        t = np.array([float(r[0]) for r in self.deriv])
        sides = [("left" if r[1] == "-" else "right") for r in self.deriv]
        return t, sides, np.array([[float(r[i]) for i in cols] for r in self.deriv])


def flat(values):
    """Points (m, rows, cols) or (m, D) as the CLI's rows: (m, rows * cols), row-major."""
    values = np.asarray(values)
    return values.reshape(values.shape[0], -1)
