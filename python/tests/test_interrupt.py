"""Ctrl-C: a Python process running a long construction or run_config gets
SIGINT and raises KeyboardInterrupt promptly (the library stops at its next
interruption point); a sweep leaves a folder that resume=True finishes to the
uninterrupted table, as the README's resume contract promises for a killed
run. A construction without interruption points (a direct method) raises
KeyboardInterrupt when it returns, and no curve is kept."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
import unittest

import riembez
from helpers import CLI, SOURCE_DIR

HERE = os.path.dirname(os.path.abspath(__file__))
# In the sanitizer build (ASan and UBSan make the numerics 20-50x slower and
# the interpreter's exit slower) the problems are a tenth of the size, so that
# one step between interruption points is as short as here, and the bound on
# the delay from SIGINT to exit covers the instrumented teardown.
SANITIZED = os.environ.get("RIEMBEZ_SANITIZED") == "1"
WALK_SO3, WALK_S2, MAX_DELAY = (2000, 1500, 5.0) if SANITIZED else (20000, 6000, 1.0)


class Child:
    """A Python child running `code` (which prints "ready" when it starts the long call), with this test's
    environment."""

    def __init__(self, code):
        self.process = subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], cwd=HERE,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.process.stdout.readline()
        if line.strip() != "ready":
            self.process.kill()
            raise AssertionError(f"the child did not start: {line!r} {self.process.stderr.read()}")

    def interrupt(self, timeout=60):
        """SIGINT; then (seconds from the signal to the child's exit, stdout, stderr)."""
        sent = time.monotonic()
        self.process.send_signal(signal.SIGINT)
        out, err = self.process.communicate(timeout=timeout)
        return time.monotonic() - sent, out, err


class ConstructionIsInterrupted(unittest.TestCase):
    def test_an_iterative_construction_stops_at_its_next_step(self):
        # 1200 fixed-point sweeps of sa-c2-exact over 20000 knots (tolerance unreachable): about 10 s here when
        # left to run, each sweep about 8 ms.
        child = Child("""
            import sys, time, riembez
            from helpers import random_walk
            R = random_walk("SO(3)", WALK_N, 0.5, 1)
            print("ready", flush=True)
            start = time.monotonic()
            curve = None
            try:
                curve = riembez.interpolate(R, method="sa-c2-exact", solver="fixed-point", tolerance=1e-300,
                                            max_iterations=1200)
            except KeyboardInterrupt:
                print(f"interrupted after {time.monotonic() - start:.3f} s, curve {curve}", flush=True)
                sys.exit(3)
            print(f"finished after {time.monotonic() - start:.3f} s", flush=True)
        """.replace("WALK_N", str(WALK_SO3)))
        time.sleep(0.5)
        delay, out, err = child.interrupt()
        self.assertEqual(child.process.returncode, 3, out + err)
        self.assertRegex(out, r"^interrupted after [0-9.]+ s, curve None\n$")
        self.assertLess(delay, MAX_DELAY, f"KeyboardInterrupt {delay:.2f} s after SIGINT")

    def test_a_direct_construction_raises_when_it_returns(self):
        # sa-c1 on 6000 points of S^2 (every point's log in every tangent space): about 3.5 s here, with no
        # interruption point after the one before it builds.
        child = Child("""
            import sys, time, riembez
            from helpers import random_walk
            R = random_walk("S^2", WALK_N, 0.5, 1)
            print("ready", flush=True)
            start = time.monotonic()
            curve = None
            try:
                curve = riembez.interpolate(R, method="sa-c1", manifold="S^2")
            except KeyboardInterrupt:
                print(f"interrupted after {time.monotonic() - start:.3f} s, curve {curve}", flush=True)
                sys.exit(3)
            print(f"finished after {time.monotonic() - start:.3f} s", flush=True)
        """.replace("WALK_N", str(WALK_S2)))
        time.sleep(0.3)
        delay, out, err = child.interrupt()
        self.assertEqual(child.process.returncode, 3, out + err)
        self.assertRegex(out, r"^interrupted after [0-9.]+ s, curve None\n$")


CONFIG = """\
name: py-interrupt
description: many small cells, so that Ctrl-C lands in the middle of the run
methods: [sa-c1, sa-c2-exact]
manifold: SO(3)
generator: random-walk
grid: {N: [8], sigma: [0.5], seeds: 300}
metrics: [interp_err_max, c1_defect_max, c2_defect_max, msa]
"""


def cell_files(out):
    cells = os.path.join(out, "cells")
    if not os.path.isdir(cells):
        return 0
    return sum(1 for f in os.listdir(cells) if f.endswith(".csv") and not f.endswith(".conv.csv"))


class RunConfigIsInterrupted(unittest.TestCase):
    def test_ctrl_c_leaves_a_folder_that_resume_finishes(self):
        with tempfile.TemporaryDirectory(prefix="riembez-pyint-") as d:
            config = os.path.join(d, "py-interrupt.yaml")
            with open(config, "w") as f:
                f.write(CONFIG)
            out, ref = os.path.join(d, "out"), os.path.join(d, "ref")
            child = Child(f"""
                import riembez
                print("ready", flush=True)
                riembez.run_config({config!r}, out={out!r}, jobs=2)
                print("finished", flush=True)
            """)
            deadline = time.monotonic() + 60
            while cell_files(out) < 5 and time.monotonic() < deadline:
                time.sleep(0.01)
            delay, stdout, stderr = child.interrupt()
            # An uncaught KeyboardInterrupt: Python's traceback, then the exit by SIGINT.
            self.assertEqual(child.process.returncode, -signal.SIGINT, stdout + stderr)
            self.assertIn("KeyboardInterrupt", stderr)
            self.assertNotIn("finished", stdout)
            self.assertLess(delay, 1.5, f"the child exited {delay:.2f} s after SIGINT")
            done = cell_files(out)
            self.assertGreaterEqual(done, 5)
            self.assertLess(done, 300)
            self.assertIn(f"[run] interrupted: {done} of 300 cells done; --resume finishes the run in {out}", stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "table.csv")))
            with open(os.path.join(out, "meta.json")) as f:
                meta = json.load(f)
            self.assertEqual(meta["status"], "interrupted")
            self.assertEqual(meta["cells"]["done"], done)

            # Without resume the folder is refused, as the CLI refuses a killed run's; with it, the rest is run.
            with self.assertRaisesRegex(ValueError, "resume"):
                riembez.run_config(config, out=out, quiet=True)
            riembez.run_config(config, out=out, resume=True, quiet=True)
            with open(os.path.join(out, "meta.json")) as f:
                meta = json.load(f)
            self.assertEqual((meta["status"], meta["invocations"]), ("complete", 2))
            self.assertEqual((meta["cells"]["skipped"], meta["cells"]["run_now"]), (done, 300 - done))
            subprocess.run([CLI, "run", config, "--out", ref, "--quiet"], check=True, capture_output=True)
            compare = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "scripts", "compare_results.py"),
                                      out, ref], capture_output=True, text=True)
            self.assertEqual(compare.returncode, 0, compare.stdout + compare.stderr)


if __name__ == "__main__":
    unittest.main()
