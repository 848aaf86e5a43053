"""The one plot style of riembez: a fixed colour and marker per method (the
same in every figure), matplotlib settings, CSV reading helpers and atomic
PNG writing. Imported by plot.py, render_fig1.py and make_report.py."""
import csv
import math
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# One colour per method, across every figure. The paper's methods in warm
# colours, ours and the alternatives in cool ones, the yardstick in black.
METHOD_STYLE = {
    "sa-c1": ("#1f77b4", "o"),
    "sa-c1-local": ("#aec7e8", "o"),
    "sa-c2-printed": ("#d62728", "v"),
    "sa-c2": ("#ff7f0e", "^"),
    "sa-c2-exact": ("#2ca02c", "s"),
    "sa-c2-shoot": ("#17becf", "D"),
    "popiel-noakes": ("#8c564b", "P"),
    "msa-ceres": ("#9467bd", "X"),
    "riemannian-cubic": ("#000000", "*"),
    "shoemake": ("#e377c2", "<"),
    "squad": ("#7f7f7f", ">"),
    "rotation-spline": ("#bcbd22", "h"),
}
_EXTRA = ["#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173", "#3182bd", "#e6550d", "#31a354"]
METHOD_ORDER = list(METHOD_STYLE)

# Values at or below this are drawn on it in log plots (exact zeros, e.g. the
# interpolation error of a method that interpolates exactly).
LOG_FLOOR = 1e-17


def color(method):
    if method in METHOD_STYLE:
        return METHOD_STYLE[method][0]
    return _EXTRA[sum(map(ord, method)) % len(_EXTRA)]


def marker(method):
    return METHOD_STYLE.get(method, (None, "o"))[1]


def method_sort_key(method):
    return (METHOD_ORDER.index(method) if method in METHOD_ORDER else len(METHOD_ORDER), method)


def apply():
    plt.rcParams.update({
        "figure.dpi": 110,
        "savefig.dpi": 110,
        "font.size": 9,
        "axes.titlesize": 10,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "legend.fontsize": 7,
        "legend.frameon": False,
        "lines.linewidth": 1.4,
        "lines.markersize": 4,
    })


def savefig(fig, path):
    """Writes the figure to path atomically (a temporary file, then rename),
    so that an interrupted run leaves no half-written PNG."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".png", dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, format="png", bbox_inches="tight")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
        plt.close(fig)


def write_text_atomic(path, text):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def read_csv(path):
    """The rows of a CSV file as dicts; [] if the file does not exist."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key):
    """row[key] as a float, or None if empty/missing/not finite."""
    v = row.get(key, "")
    if v is None or v == "":
        return None
    try:
        x = float(v)
    except ValueError:
        return None
    return x if math.isfinite(x) else None


def median(values):
    v = sorted(values)
    if not v:
        return None
    k = len(v) // 2
    return v[k] if len(v) % 2 else 0.5 * (v[k - 1] + v[k])


def quantile(values, q):
    v = sorted(values)
    if not v:
        return None
    x = q * (len(v) - 1)
    lo = int(math.floor(x))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (x - lo) * (v[hi] - v[lo])


def fit_power(xs, ys):
    """Least-squares slope p of log y = p log x + c over the positive pairs;
    None if fewer than two."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x and y and x > 0 and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def cpu_model():
    """The CPU's model name from /proc/cpuinfo ("" where there is none):
    the benchmark reports name the machine they ran on."""
    try:
        with open("/proc/cpuinfo") as f:
            return next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), "")
    except OSError:
        return ""
