#!/usr/bin/python3
"""Smoke tests of the Python scripts (plot.py, render_fig1.py, make_report.py)
on a small results folder made by the real `riembez` binary. Run by ctest
(tests/CMakeLists.txt) as: test_scripts.py RIEMBEZ_BINARY SOURCE_DIR.

They check that the scripts run, write non-empty PNGs and a report that names
every method of the table, and refuse bad input with a message; the pictures
themselves are to be looked at."""
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

BIN = SRC = None
PY = "/usr/bin/python3"

CONFIG = """name: scripts-smoke
methods: [sa-c1, sa-c2, sa-c2-exact, msa-ceres, riemannian-cubic, shoemake]
metric_options: {eval_samples: 5}
studies:
  - name: walk
    generator: random-walk
    grid:
      n: [3]
      N: [3, 4, 6]
      sigma: [0.3, 0.6, 1.0]
      seeds: 2
  - name: conv
    generator: {kind: smooth, span: 2}
    grid:
      n: [3]
      h: {from: 0.5, to: 0.125, factor: 0.5}
  - name: sphere
    manifold: S^2
    generator: {kind: smooth, span: 2}
    grid:
      h: [0.5, 0.25]
"""

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def is_png(path):
    with open(path, "rb") as f:
        head = f.read(8)
    return head == PNG_MAGIC and os.path.getsize(path) > 2000


class ScriptsOnASmallResultsFolder(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="riembez-test-scripts-")
        cls.results = os.path.join(cls.tmp, "results")
        cfg = os.path.join(cls.tmp, "scripts-smoke.yaml")
        with open(cfg, "w") as f:
            f.write(CONFIG)
        r = run([BIN, "run", cfg, "--quiet", "--out", os.path.join(cls.results, "scripts-smoke")])
        assert r.returncode == 0, r.stderr
        fig1 = os.path.join(cls.results, "fig1")
        os.makedirs(fig1)
        cls.fig1_methods = ["sa-c2-printed", "sa-c2", "sa-c2-exact", "sa-c1"]
        for m in cls.fig1_methods:
            r = run([BIN, "interpolate", "--method", m, "--input", os.path.join(SRC, "configs/data/paper-fig1.csv"),
                     "--samples", "121", "--output", os.path.join(fig1, f"{m}.curve.csv"),
                     "--json", os.path.join(fig1, f"{m}.summary.json"), "--jets", os.path.join(fig1, f"{m}.jets.csv")])
            assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def script(self, name):
        return os.path.join(SRC, "scripts", name)

    def test_plot_writes_every_kind_of_figure(self):
        folder = os.path.join(self.results, "scripts-smoke")
        r = run([PY, self.script("plot.py"), folder])
        self.assertEqual(r.returncode, 0, r.stderr)
        paths = r.stdout.split()
        kinds = {os.path.basename(p).split("_")[0].replace(".png", "") for p in paths}
        self.assertEqual(kinds, {"vs-N", "msa-ratio-vs-sigma", "traces", "orders", "construct-vs-N"})
        for p in paths:
            self.assertTrue(p.startswith(os.path.join(folder, "plots")), p)
            self.assertTrue(is_png(p), p)
        # no temporary files left behind
        self.assertFalse([f for f in os.listdir(os.path.join(folder, "plots")) if f.startswith(".tmp")])

    def test_plot_refuses_a_folder_without_a_table(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty, exist_ok=True)
        r = run([PY, self.script("plot.py"), empty])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("table.csv", r.stderr)

    def test_render_fig1_draws_the_die_and_the_jets(self):
        out = os.path.join(self.tmp, "fig1-out")
        r = run([PY, self.script("render_fig1.py"), "sa-c1", "--fig1-dir", os.path.join(self.results, "fig1"),
                 "--out", out, "--data", os.path.join(SRC, "configs/data/paper-fig1.csv")])
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("fig1_die.png", "fig1_jets.png"):
            self.assertTrue(is_png(os.path.join(out, name)), name)

    def test_render_fig1_names_a_missing_curve(self):
        r = run([PY, self.script("render_fig1.py"), "squad", "--fig1-dir", os.path.join(self.results, "fig1"),
                 "--out", os.path.join(self.tmp, "x")])
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("squad.curve.csv", r.stderr)

    def test_report_mentions_every_method_of_the_table(self):
        out = os.path.join(self.tmp, "paper", "reproduction.md")
        r = run([PY, self.script("make_report.py"), "--results", self.results, "--out", out,
                 "--tests", os.path.join(SRC, "tests")])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            text = f.read()
        methods = set()
        with open(os.path.join(self.results, "scripts-smoke", "table.csv")) as f:
            header = f.readline().strip().split(",")
            k = header.index("method")
            for line in f:
                methods.add(line.split(",")[k])
        self.assertGreaterEqual(len(methods), 6)
        for m in methods:  # a row of the comparison table
            self.assertIn(f"| `{m}` | ", text.split("## All methods compared")[1], m)
        for m in self.fig1_methods:  # a row of the Fig. 1 table
            self.assertIn(f"| `{m}` | ", text.split("## Figure 1")[1], m)
        self.assertIn("## The ERRATA items", text)
        self.assertIsNone(re.search(r"\b(nan|inf)\b", text, re.I), "a non-finite number in the report")
        for item in range(1, 15):
            self.assertIn(f"\n{item}. **", text, f"ERRATA item {item}")

    def test_report_counts_the_sa_c1_rows_noting_theorem_1_broken(self):
        out = os.path.join(self.tmp, "paper-t1", "reproduction.md")
        r = run([PY, self.script("make_report.py"), "--results", self.results, "--out", out,
                 "--tests", os.path.join(SRC, "tests")])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            text = f.read()
        with open(os.path.join(self.results, "scripts-smoke", "table.csv"), newline="") as f:
            rows = [row for row in csv.DictReader(f) if row["method"] == "sa-c1"]
        noted = [row for row in rows if row["notes"].startswith("Theorem 1 hypothesis broken:")]
        # sigma = 1.0 walks have pairs two steps apart beyond pi/2, sigma = 0.3 with N = 3 none.
        self.assertGreater(len(noted), 0)
        self.assertLess(len(noted), len(rows))
        self.assertIn(f"| scripts-smoke | {len(rows)} | {len(noted)} |", text)

    def test_report_answers_c2_at_the_cubic_cubic_knots_from_the_table(self):
        out = os.path.join(self.tmp, "paper-cubic", "reproduction.md")
        r = run([PY, self.script("make_report.py"), "--results", self.results, "--out", out,
                 "--tests", os.path.join(SRC, "tests")])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            text = f.read()
        with open(os.path.join(self.results, "scripts-smoke", "table.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        for row in rows:  # the split covers every knot: c2_defect_max is the larger part
            parts = [float(row[k]) for k in ("c2_defect_cubic_max", "c2_defect_end_max") if row[k] != ""]
            if row["status"] == "ok" and row["method"].startswith("sa-"):
                self.assertEqual(row["c2_defect_end_max"] != "", True, row["cell"])
                self.assertEqual(row["c2_defect_cubic_max"] != "", int(row["N"]) >= 4, row["cell"])
                self.assertEqual(max(parts), float(row["c2_defect_max"]), row["cell"])
            if row["method"] in ("rotation-spline", "riemannian-cubic"):  # not Bezier pieces: no split
                self.assertEqual(parts, [], row["method"])
        beyond = text.split("## Beyond SO(n)")[1]
        self.assertIn("C2 at the cubic-cubic knots?**", beyond)
        for space in ("S^2", "SO(3)"):
            sa = [row for row in rows if row["manifold"] == space and row["method"] == "sa-c2" and int(row["N"]) >= 4]
            ok = [row for row in sa if row["status"] == "ok" and row["c2_defect_cubic_max"] != ""]
            inside = [row for row in ok if "leaves the injectivity radius" not in row["notes"]]
            self.assertGreater(len(inside), 0, space)  # N = 4 with h = 0.5 stays inside
            failed = sum(row["status"] != "ok" for row in sa)
            self.assertIn(f"| scripts-smoke | {space} | {len(sa)} | {failed} | {len(inside)} (N = ", beyond, space)
            self.assertIn(f"- On {space} (scripts-smoke): yes, to round-off, in the {len(inside)} rows", beyond, space)


if __name__ == "__main__":
    BIN, SRC = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
