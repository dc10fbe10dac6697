#!/usr/bin/env python3
"""An initializer written in Python: defined, flown, and swept against Baseline (docs/python.md).

  PYTHONPATH=build/python /usr/bin/python3 examples/python/my_initializer.py [--out DIR] [--quick]

The same file is a CLI plugin (its classes register; the part under __main__ does not run):

  warmstart --plugin examples/python/my_initializer.py fly --scene poles --initializer clearance-arc

`clearance-arc` starts from the straight line to the local target and moves each waypoint
sideways to where the map snapshot's ESDF gives it the most clearance (a few candidate offsets),
with durations from the path length at the speed limit. It reads the map, not the depth image.
"""
import argparse
import os
import sys

import numpy as np

import warmstart


@warmstart.initializer("clearance-arc", reads_depth=False)
class ClearanceArc:
    """The straight line, each waypoint moved sideways to the most clearance on the map."""
    defaults = {"max_offset_m": 1.5, "offsets": 7}

    def __init__(self, max_offset_m, offsets):
        if max_offset_m < 0 or offsets < 1:
            raise ValueError("expected max_offset_m >= 0 and offsets >= 1")
        self.candidates_m = np.linspace(-max_offset_m, max_offset_m, offsets)

    def initialize(self, obs):
        d, m = obs.D, obs.M
        start = np.asarray(obs.start["position"], dtype=float)
        target = np.asarray(obs.target["position"], dtype=float)
        along = target[:2] - start[:2]
        side = np.array([-along[1], along[0]]) / max(np.linalg.norm(along), 1e-9)
        waypoints = np.zeros((d, m - 1))
        for i in range(m - 1):
            on_line = start + (target - start) * (i + 1) / m
            tries = np.repeat(on_line[None, :], len(self.candidates_m), axis=0)
            tries[:, :2] += self.candidates_m[:, None] * side[None, :]
            # the most clearance, and of equals the smallest detour
            score = np.minimum(obs.esdf(tries), 2.0) - 1e-3 * np.abs(self.candidates_m)
            waypoints[:, i] = tries[int(np.argmax(score)), :d]
        points = np.column_stack([start[:d], waypoints, target[:d]])
        lengths = np.linalg.norm(np.diff(points, axis=1), axis=0)
        durations = np.clip(lengths / obs.max_speed_mps, obs.min_piece_duration_s,
                            obs.max_piece_duration_s)
        return waypoints, durations


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="out/python-example", help="the sweep's directory")
    parser.add_argument("--quick", action="store_true", help="one scene, one world (the tests)")
    args = parser.parse_args()

    flight = warmstart.fly(scene="poles", seed=1, initializer="clearance-arc")
    record = flight["record"]
    print(f"fly poles seed 1 with clearance-arc: success {record['success']}, "
          f"{record['replans']} replans, {record['mean_iterations']:.1f} iterations a replan, "
          f"flown {len(flight['flown']['t_s'])} samples")

    config = {"schema": "warmstart.sweep/1", "name": "python-example",
              "scenes": ["poles"] if args.quick else ["poles", "forest"],
              "world_seeds": [1] if args.quick else [1, 2, 3],
              "flight": {"retry": "paper"},
              "planners": [{"initializer": "uniform", "label": "Baseline"},
                           {"initializer": "clearance-arc", "label": "Clearance arc"}]}
    summary = warmstart.sweep(config, args.out, jobs=2, resume=True)
    print(f"sweep: {summary['ran']} flights ran, {summary['skipped']} already recorded")
    print(warmstart.report(args.out, table="planning"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
