#!/usr/bin/env python3
"""What a Python initializer costs per replan, and what releasing the GIL buys (issue 31).

  PYTHONPATH=build/python taskset -c 1 /usr/bin/python3 benchmarks/python/initializer_overhead.py
  PYTHONPATH=build/python /usr/bin/python3 benchmarks/python/initializer_overhead.py --threads

1. Per replan: each Initialize call timed in C++ (warmstart._core.time_initializer, the GIL
   released around the loop as in a flight) for a no-op Python initializer (it returns arrays
   made once), a straight-line one written with numpy, and the C++ `uniform`, on the observation
   `solve` makes for examples/problems/poles.json. Median and 10th-90th percentiles over
   `--repetitions` calls, in `--rounds` rounds interleaved (reported: the median of the rounds'
   medians, and their spread).
2. --threads: wall time of 2 x N `multistart` solves on two Python threads against the same
   solves one after the other (the ratio; needs 2 free cores).
"""
import argparse
import os
import statistics
import threading
import time

import numpy as np

import warmstart

HERE = os.path.dirname(os.path.abspath(__file__))
POLES = os.path.join(HERE, "..", "..", "examples", "problems", "poles.json")


def percentile(values, q):
    return float(np.percentile(np.asarray(values), q))


def register(observation):
    guess = warmstart.solve(warmstart.Problem.load(POLES), "uniform")["initial_guess"]
    waypoints, durations = guess["waypoints"], guess["durations_s"]

    @warmstart.initializer("bench-python-noop", reads_depth=False)
    class Noop:
        def initialize(self, obs):
            return waypoints, durations

    @warmstart.initializer("bench-python-straight", reads_depth=False)
    class Straight:
        def initialize(self, obs):
            a = obs.start["position"][:obs.D]
            b = obs.target["position"][:obs.D]
            m = obs.M
            wp = np.stack([a + (b - a) * (i + 1) / m for i in range(m - 1)], axis=1)
            return wp, np.full(m, max(np.linalg.norm(b - a) / obs.max_speed_mps / m,
                                      obs.min_piece_duration_s))


def per_replan(args):
    observation = warmstart.Observation.from_problem(warmstart.Problem.load(POLES))
    register(observation)
    names = ["bench-python-noop", "bench-python-straight", "uniform"]
    medians = {n: [] for n in names}
    spread = {n: [] for n in names}
    for _ in range(args.rounds):
        for name in names:
            us = warmstart._core.time_initializer(name, observation, args.repetitions)
            medians[name].append(statistics.median(us))
            spread[name].append((percentile(us, 10), percentile(us, 90)))
    print(f"per Initialize call, us ({args.rounds} rounds x {args.repetitions} calls; "
          "median of round medians [min, max of round medians]; p10-p90 of the last round)")
    for name in names:
        m = medians[name]
        p10, p90 = spread[name][-1]
        print(f"  {name:24s} {statistics.median(m):8.2f} [{min(m):.2f}, {max(m):.2f}]   "
              f"p10-p90 {p10:.2f}-{p90:.2f}")


def threads(args):
    problem = warmstart.Problem.load(POLES)

    def work():
        for _ in range(args.solves):
            warmstart.solve(problem, "multistart")

    work()  # warm-up
    ratios = []
    for _ in range(args.rounds):
        t0 = time.perf_counter()
        work()
        work()
        sequential = time.perf_counter() - t0
        t0 = time.perf_counter()
        pool = [threading.Thread(target=work) for _ in range(2)]
        for t in pool:
            t.start()
        for t in pool:
            t.join()
        parallel = time.perf_counter() - t0
        ratios.append(sequential / parallel)
        print(f"  2 x {args.solves} multistart solves: sequential {sequential:.3f} s, "
              f"two threads {parallel:.3f} s, speed-up {sequential / parallel:.2f}")
    print(f"speed-up median {statistics.median(ratios):.2f} "
          f"[{min(ratios):.2f}, {max(ratios):.2f}] over {args.rounds} rounds")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repetitions", type=int, default=2000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", action="store_true", help="measure the GIL release instead")
    parser.add_argument("--solves", type=int, default=40)
    args = parser.parse_args()
    (threads if args.threads else per_replan)(args)


if __name__ == "__main__":
    main()
