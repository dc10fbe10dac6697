#!/usr/bin/env python3
"""The C++ `reference` solver against SciPy's L-BFGS-B itself (issue 28).

SciPy (Debian's python3-scipy) minimises this project's own cost and gradient, through the
ctypes entry points of libwarmstart_scipy_bridge.so, from the same guesses, on the replanning
problems of recorded Baseline flights, with the reference implementation's call:
minimize(method="L-BFGS-B", jac=..., bounds=None, tol=1e-4, options maxcor 10, maxls 20,
maxiter 15000, maxfun 15000). The C++ solver (optimizer preset "reference") solves the same
problems. Every flight starts from the same state towards the same goal, so its first replans,
before an obstacle is mapped, are the same problem in every scene: a problem is counted once
(same x0 and the same cost there). Passes when at least --min-problems distinct problems were
solved, the stop reasons agree on >= 90% of them and the median absolute difference in
iterations (SciPy's nit) is <= 1.

    scipy_reference_test.py --bridge path/to/libwarmstart_scipy_bridge.so [--min-problems 50]
"""
import argparse
import ctypes
import statistics
import sys

import numpy as np

try:
    from scipy.optimize import minimize
except ImportError:  # pragma: no cover - Debian's python3-scipy is a dependency
    print("scipy_reference_test: scipy is missing (scripts/install-deps.sh installs "
          "python3-scipy); run this test with /usr/bin/python3", file=sys.stderr)
    sys.exit(2)

# Flights whose replans are the test problems: generated scenes, world seeds.
SOURCE_FLIGHTS = [("poles", 1), ("bricks", 1), ("random-7", 1), ("forest", 2), ("random-5", 3),
                  ("random-9", 4)]
PROBLEMS_PER_FLIGHT = 20


def open_bridge(path):
    lib = ctypes.CDLL(path)
    lib.warmstart_bridge_record.argtypes = [ctypes.c_char_p, ctypes.c_uint64, ctypes.c_int]
    lib.warmstart_bridge_record.restype = ctypes.c_int
    lib.warmstart_bridge_error.restype = ctypes.c_char_p
    lib.warmstart_bridge_size.argtypes = [ctypes.c_int]
    lib.warmstart_bridge_size.restype = ctypes.c_int
    lib.warmstart_bridge_x0.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_double)]
    lib.warmstart_bridge_cost.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_double),
                                          ctypes.POINTER(ctypes.c_double)]
    lib.warmstart_bridge_cost.restype = ctypes.c_double
    lib.warmstart_bridge_solve.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_int),
                                           ctypes.POINTER(ctypes.c_int)]
    lib.warmstart_bridge_solve.restype = ctypes.c_int
    lib.warmstart_bridge_stop_reason_name.argtypes = [ctypes.c_int]
    lib.warmstart_bridge_stop_reason_name.restype = ctypes.c_char_p
    return lib


def as_pointer(array):
    return array.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class Cost:
    """fun and jac for SciPy; one C++ evaluation serves both at the same x."""

    def __init__(self, lib, index, n):
        self.lib, self.index, self.n = lib, index, n
        self.x, self.f, self.g = None, None, None

    def _at(self, x):
        x = np.ascontiguousarray(x, dtype=np.float64)
        if self.x is None or not np.array_equal(x, self.x):
            grad = np.zeros(self.n)
            self.f = self.lib.warmstart_bridge_cost(self.index, as_pointer(x), as_pointer(grad))
            self.x, self.g = x.copy(), grad

    def fun(self, x):
        self._at(x)
        return self.f

    def jac(self, x):
        self._at(x)
        return self.g.copy()


def scipy_stop_reason(result):
    message = result.message
    if isinstance(message, bytes):
        message = message.decode()
    if "NORM_OF_PROJECTED_GRADIENT" in message:
        return "gradient"
    if "REL_REDUCTION_OF_F" in message:
        return "relative_cost"
    if "ABNORMAL_TERMINATION_IN_LNSRCH" in message:
        return "line_search_failed"
    if "ITERATIONS REACHED LIMIT" in message or "TOTAL NO. of" in message:
        return "max_iterations"
    return "other: " + message


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bridge", required=True)
    parser.add_argument("--min-problems", type=int, default=50)
    args = parser.parse_args()
    lib = open_bridge(args.bridge)
    count = 0
    for scene, seed in SOURCE_FLIGHTS:
        count = lib.warmstart_bridge_record(scene.encode(), seed, PROBLEMS_PER_FLIGHT)
        if count < 0:
            print("scipy_reference_test: recording %s seed %d failed: %s"
                  % (scene, seed, lib.warmstart_bridge_error().decode()), file=sys.stderr)
            return 1
    same, differences, rows, seen = 0, [], [], set()
    for i in range(count):
        n = lib.warmstart_bridge_size(i)
        x0 = np.zeros(n)
        lib.warmstart_bridge_x0(i, as_pointer(x0))
        cost = Cost(lib, i, n)
        identity = (x0.tobytes(), cost.fun(x0))
        if identity in seen:
            continue
        seen.add(identity)
        result = minimize(cost.fun, x0, method="L-BFGS-B", jac=cost.jac, bounds=None, tol=1e-4,
                          options={"maxcor": 10, "maxfun": 15000, "maxiter": 15000,
                                   "maxls": 20})
        iterations, evaluations = ctypes.c_int(0), ctypes.c_int(0)
        reason = lib.warmstart_bridge_solve(i, ctypes.byref(iterations), ctypes.byref(evaluations))
        ours = lib.warmstart_bridge_stop_reason_name(reason).decode()
        theirs = scipy_stop_reason(result)
        same += ours == theirs
        differences.append(abs(iterations.value - result.nit))
        rows.append((i, theirs, result.nit, result.nfev, ours, iterations.value,
                     evaluations.value, result.fun))

    solved = len(rows)
    if solved < args.min_problems:
        print("scipy_reference_test: only %d distinct problems recorded, need %d"
              % (solved, args.min_problems), file=sys.stderr)
        return 1
    print("problem | scipy stop | nit | nfev | C++ stop | iterations | evaluations | scipy cost")
    for row in rows:
        print("%d | %s | %d | %d | %s | %d | %d | %.6g" % row)
    share = same / solved
    median = statistics.median(differences)
    print("scipy_reference_test: %d distinct problems of %d recorded; same stop reason on %d (%.1f%%); median "
          "|delta iterations| %.1f, mean %.2f, max %d"
          % (solved, count, same, 100 * share, median, statistics.mean(differences), max(differences)))
    failed = False
    if share < 0.9:
        print("FAIL: the stop reasons agree on %.1f%% < 90%% of the problems" % (100 * share))
        failed = True
    if median > 1:
        print("FAIL: median |delta iterations| %.1f > 1" % median)
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
