"""Construction and batch evaluation release the GIL: a Python thread keeps
running while they work. A ticker thread records time.perf_counter() about
every millisecond; while a C++ call holds the GIL it cannot run at all, so
the longest gap between its ticks during the call would be the whole call.
The calls below take a few hundred milliseconds, so the test asks for a gap
under half the call's time: robust on a loaded machine, and it fails when the
GIL is held (checked by building the module without the release)."""

import threading
import time
import unittest

import numpy as np

import riembez
from helpers import random_walk


class Ticker:
    def __init__(self):
        self.ticks = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.ticks.append(time.perf_counter())
            time.sleep(0.001)

    def __enter__(self):
        self._thread.start()
        while not self.ticks:
            time.sleep(0.001)
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join()

    def longest_gap(self, a, b):
        """The longest stretch of [a, b] without a tick."""
        inside = [t for t in self.ticks if a <= t <= b]
        edges = [a] + inside + [b]
        return max(y - x for x, y in zip(edges, edges[1:]))


def timed(ticker, call):
    a = time.perf_counter()
    result = call()
    b = time.perf_counter()
    return result, b - a, ticker.longest_gap(a, b)


class TheGilIsReleased(unittest.TestCase):
    def test_during_construction(self):
        # sa-c1 on SO(3) is O(N^2) logs: a few hundred milliseconds at N = 1500.
        points = random_walk("SO(3)", 1500, 0.3, 1)
        with Ticker() as ticker:
            _, took, gap = timed(ticker, lambda: riembez.interpolate(points, method="sa-c1"))
        print(f"construction: {took * 1e3:.0f} ms, longest gap between ticks {gap * 1e3:.1f} ms")
        self.assertGreater(took, 0.05, "the construction is too quick to tell anything")
        self.assertLess(gap, 0.5 * took)

    def test_during_batch_evaluation(self):
        # Jets on SPD(3) take the generic Taylor2 path (about 20 us each).
        curve = riembez.interpolate(random_walk("SPD(3)", 10, 0.4, 2), manifold="SPD(3)", method="sa-c1")
        t = np.linspace(curve.t_begin, curve.t_end, 15000)
        with Ticker() as ticker:
            _, took, gap = timed(ticker, lambda: curve(t, order=2))
        print(f"evaluation: {took * 1e3:.0f} ms, longest gap between ticks {gap * 1e3:.1f} ms")
        self.assertGreater(took, 0.05, "the evaluation is too quick to tell anything")
        self.assertLess(gap, 0.5 * took)

    def test_two_constructions_in_parallel_give_the_sequential_curves(self):
        data = [random_walk("S^2", 400, 0.3, s) for s in (3, 4)]
        sequential = [riembez.interpolate(p, method="sa-c1", manifold="S^2") for p in data]
        results = [None, None]

        def build(k):
            results[k] = riembez.interpolate(data[k], method="sa-c1", manifold="S^2")

        threads = [threading.Thread(target=build, args=(k,)) for k in (0, 1)]
        for th in threads:
            th.start()
        for th in threads:
            th.join(timeout=120)
        t = np.linspace(0, 400, 2001)
        for k in (0, 1):
            self.assertIsNotNone(results[k])
            self.assertTrue(np.array_equal(results[k](t), sequential[k](t)))


if __name__ == "__main__":
    unittest.main()
