"""riembez: smooth interpolation on Riemannian symmetric spaces, from numpy.

The spaces are SO(n), R^m, S^d, SPD(n), Gr(n,k) and H^d; the methods are the
library's (``riembez.methods()``), the same code the ``riembez`` command line
runs. In the spirit of scipy.spatial.transform::

    import numpy as np
    import riembez

    R = riembez.Manifold("SO(3)").random_point(seed=1, size=11)  # (11, 3, 3)
    curve = riembez.interpolate(R)                   # sa-c2-exact, t_i = i
    t = np.linspace(curve.t_begin, curve.t_end, 1001)
    values, velocities, accelerations = curve(t, order=2)
    w = curve.angular_rate(t)                        # scipy's RotationSpline(t, 1)
    curve.metrics()                                  # the CLI's --json metrics

Points are numpy arrays in the CLI's layouts: (N+1, n, n) matrices for SO(n)
and SPD(n), (N+1, n, k) bases for Gr(n,k), (N+1, D) vectors for R^m, S^d and
H^d; (N+1, rows*cols) row-major is accepted too. A curve returns points in
the same layout: (len(t), n, n) or (len(t), D).

Errors: bad input raises ValueError with the library's message; a method
that fails on valid input raises RuntimeError, and riembez.CutLocusError
(a RuntimeError) when a logarithm meets the cut locus (its .a and .b are the
two points); evaluating outside [t_begin, t_end] with extrapolate="error"
raises riembez.OutOfRangeError (a ValueError).

Construction, batch evaluation, metrics and run_config release the GIL, so
other Python threads run meanwhile.

Ctrl-C (from the main thread) raises KeyboardInterrupt in a construction at
the method's next interruption point (before it builds, every Ceres
iteration, every Newton step or fixed-point sweep of sa-c2-exact, every
solve of rotation-spline's fixed point; a direct method, such as sa-c1 or
squad, when it returns), and in run_config between cells and methods; the
interrupted sweep's folder then says "interrupted" in meta.json and
run_config(..., resume=True) finishes it.

A Curve pickles as its problem and method (rebuilt when unpickled, and
checked bit for bit against a fingerprint of the original), so curves can
go to a process pool; a Manifold pickles as its spec.
"""

import numbers
import os

import numpy as np

from . import _riembez
from ._riembez import Curve, CutLocusError, Manifold, OutOfRangeError

__version__ = _riembez.__version__

__all__ = [
    "Curve",
    "CutLocusError",
    "Manifold",
    "OutOfRangeError",
    "interpolate",
    "methods",
    "run_config",
    "__version__",
]

# End conditions (None: each method's own; the others as the CLI's --ends).
_ENDS = (None, "paper", "natural", "clamped", "periodic")


def _is_scipy_rotation(obj):
    # Recognised by its type's module, so that scipy is never imported here.
    return type(obj).__module__.startswith("scipy.spatial.transform") and hasattr(obj, "as_matrix")


def _option_text(key, value):
    """A method option as the text the library parses (Options: key -> string)."""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # the shortest text that reads back to the same double
    raise TypeError(f"option {key!r}: expected a string, number or bool, got {type(value).__name__}")


def interpolate(points, times=None, method="sa-c2-exact", manifold=None, ends=None, *, end_velocities=None,
                t0=None, dt=None, max_step_ratio=None, **options):
    """Interpolate the points with a method; returns a riembez.Curve.

    points: (N+1, n, n) or (N+1, n, k) matrices, (N+1, D) vectors, or
        (N+1, rows*cols) row-major; for SO(3) also a scipy Rotation stack.
    times: None (t_i = t0 + i dt, t0 = 0 and dt = 1 unless given) or N+1
        strictly increasing times. Times uniform to 1e-9 dt are the uniform
        knots (as the CLI reads a time column); other times need a method
        whose entry in methods() has nonuniform_times (every method but
        sa-c2-printed, which raises ValueError unless given the option
        parametrisation="unit"). Non-uniform times are refused (ValueError
        naming the indices of both steps) when the largest step is more than
        max_step_ratio times the smallest.
    method: a name from riembez.methods() (default "sa-c2-exact").
    manifold: a spec ("S^2", "SPD(3)", "Gr(4,2)", ...) or a riembez.Manifold;
        None: SO(n), inferred from square matrices as the CLI does.

    The data are checked as the CLI's reader checks a data file, by the same
    code: consecutive points on each other's cut locus (no unique geodesic
    between them) raise ValueError naming their indices, as do the step
    ratio above, points off the manifold and times that do not increase.
    ends: None (each method's own end conditions), "paper", "natural",
        "clamped" or "periodic", as the CLI's --ends (a method that cannot
        honour them raises ValueError; periodic data repeat the first point
        last).
    end_velocities: with ends="clamped", (v0, vN): the velocities at t_0 and
        t_N in the points' shape (or their 2D numbers flat, row-major).
    max_step_ratio: that cap, a number in [1, 1e300]; None: the CLI's default
        (1e6), as its --max-step-ratio.
    **options: the method's options (methods()[name]["options"]); values
        may be strings, numbers or bools. An unknown key raises ValueError.
    """
    if ends not in _ENDS:
        raise ValueError(f"ends={ends!r}: expected one of None, 'paper', 'natural', 'clamped', 'periodic'")
    velocities = []
    if end_velocities is not None:
        parts = end_velocities if isinstance(end_velocities, (tuple, list)) and len(end_velocities) == 2 and \
            np.ndim(end_velocities[0]) > 0 else [end_velocities]
        velocities = np.concatenate([np.asarray(v, dtype=float).reshape(-1) for v in parts]).tolist()
    if _is_scipy_rotation(points):
        if manifold is not None:
            space = manifold if isinstance(manifold, Manifold) else Manifold(manifold)
            if space.name != "SO(3)":
                raise ValueError(f"points: a scipy Rotation is a point of SO(3), not of {space.name}")
        if getattr(points, "single", False):
            raise ValueError("points: a single Rotation; interpolation needs a stack of N+1 >= 2 rotations")
        points = points.as_matrix()
    if times is not None and (t0 is not None or dt is not None):
        raise ValueError("give either times or t0/dt, not both (two sources for the times)")
    if manifold is not None and not isinstance(manifold, (str, Manifold)):
        raise TypeError("manifold: expected None, a spec such as 'S^2', or a riembez.Manifold")
    text = {key: _option_text(key, value) for key, value in options.items()}
    return _riembez._interpolate(np.asarray(points, dtype=float), manifold,
                                 None if times is None else np.asarray(times, dtype=float),
                                 0.0 if t0 is None else float(t0), 1.0 if dt is None else float(dt),
                                 method, text, "default" if ends is None else ends, velocities,
                                 _riembez._DEFAULT_MAX_STEP_RATIO if max_step_ratio is None else float(max_step_ratio))


def _curve_from_state(state):
    """A Curve rebuilt from its pickled state (Curve.__reduce__): the construction run again, held bit for bit
    to the fingerprint stored with it (pickle.UnpicklingError otherwise)."""
    return _riembez._curve_from_state(state)


def methods():
    """Every method: {name: {"description", "spaces", "nonuniform_times", "min_N", "options"}}.

    "spaces" lists where the method runs, as `riembez methods` prints it: a
    family ("S^d") when it runs on every probed size, else the sizes
    ("SO(3)").
    """
    return _riembez.methods()


def run_config(path, out=None, jobs=None, *, shard=None, resume=False, smoke=False, overwrite=False, quiet=False,
               max_cells=None):
    """Run a sweep config as `riembez run` does; returns the output folder.

    out: the folder (default: the config's output, results/<name>; with
        smoke=True a new temporary folder). jobs: worker threads (None: one
        per core). shard: "K/M". resume, smoke, overwrite, quiet: as the
        CLI's --resume, --smoke, --overwrite, --quiet. max_cells: refuse a
        grid of more cells (default 1e6).
    """
    return _riembez._run_config(os.fspath(path), "" if out is None else os.fspath(out),
                                0 if jobs is None else int(jobs), "" if shard is None else str(shard),
                                bool(resume), bool(smoke), bool(overwrite), bool(quiet),
                                1e6 if max_cells is None else float(max_cells))
