#!/usr/bin/python3
"""Tests of scripts/compare_results.py on copies of a committed results
folder (results/sweep-N): equal folders pass, timings are ignored, any other
changed field, a missing row or a missing table fails, bad input exits 2.
Run by ctest as: test_compare_results.py SOURCE_DIR."""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SRC = None
PY = "/usr/bin/python3"


def edit(path, column, value, line=0):
    """Sets `column` of data row `line` of the CSV at `path` to `value`."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    rows[1 + line][rows[0].index(column)] = value
    with open(path, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


class CompareResults(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="riembez-compare-")
        self.a = os.path.join(self.tmp, "a")
        self.b = os.path.join(self.tmp, "b")
        for d in (self.a, self.b):
            os.makedirs(d)
            for name in ("table.csv", "convergence.csv"):
                shutil.copy(os.path.join(SRC, "results", "sweep-N", name), d)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def compare(self):
        return subprocess.run([PY, os.path.join(SRC, "scripts", "compare_results.py"), self.a, self.b],
                              capture_output=True, text=True)

    def test_equal_folders_agree(self):
        r = self.compare()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("agree", r.stdout)

    def test_timings_are_not_compared(self):
        edit(os.path.join(self.b, "table.csv"), "construct_s", "123")
        edit(os.path.join(self.b, "table.csv"), "eval_ns", "456", line=5)
        edit(os.path.join(self.b, "convergence.csv"), "elapsed_s", "789")
        r = self.compare()
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_a_changed_metric_fails_and_is_named(self):
        with open(os.path.join(self.b, "table.csv"), newline="") as f:
            old = list(csv.DictReader(f))[7]["msa"]
        edit(os.path.join(self.b, "table.csv"), "msa", old + "1", line=7)
        r = self.compare()
        self.assertEqual(r.returncode, 1)
        self.assertIn("table.csv:9", r.stderr)
        self.assertIn("msa", r.stderr)

    def test_a_changed_trace_fails(self):
        edit(os.path.join(self.b, "convergence.csv"), "cost", "0")
        self.assertEqual(self.compare().returncode, 1)

    def test_a_missing_row_fails(self):
        path = os.path.join(self.b, "table.csv")
        with open(path) as f:
            lines = f.readlines()
        with open(path, "w") as f:
            f.writelines(lines[:-1])
        r = self.compare()
        self.assertEqual(r.returncode, 1)
        self.assertIn("rows", r.stderr)

    def test_a_table_in_one_folder_only_fails(self):
        os.remove(os.path.join(self.b, "convergence.csv"))
        r = self.compare()
        self.assertEqual(r.returncode, 1)
        self.assertIn("only in", r.stderr)

    def test_a_folder_without_table_is_bad_input(self):
        os.remove(os.path.join(self.b, "table.csv"))
        r = self.compare()
        self.assertEqual(r.returncode, 2)
        self.assertIn("no table.csv", r.stderr)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: test_compare_results.py SOURCE_DIR", file=sys.stderr)
        sys.exit(2)
    SRC = sys.argv.pop(1)
    unittest.main()
