"""Python initializers the contract suite runs (tests/python/CMakeLists.txt):
one that ignores the depth image and one that reads it."""
import numpy as np

import warmstart


def straight(obs, lateral_m=0.0):
    a = np.asarray(obs.start["position"][:obs.D], dtype=float)
    b = np.asarray(obs.target["position"][:obs.D], dtype=float)
    m = obs.M
    side = np.zeros(obs.D)
    if obs.D >= 2:
        d = b - a
        side[:2] = np.array([-d[1], d[0]]) / max(np.linalg.norm(d[:2]), 1e-9)
    bulge = [np.sin(np.pi * (i + 1) / m) for i in range(m - 1)]
    waypoints = np.zeros((obs.D, m - 1))
    for i in range(m - 1):
        waypoints[:, i] = a + (b - a) * (i + 1) / m + side * lateral_m * bulge[i]
    piece_s = np.linalg.norm(b - a) / obs.max_speed_mps / m
    return waypoints, np.full(m, np.clip(piece_s, obs.min_piece_duration_s,
                                         obs.max_piece_duration_s))


@warmstart.initializer("python-straight", reads_depth=False)
class Straight:
    """The straight line at the speed limit."""

    def initialize(self, obs):
        return straight(obs)


@warmstart.initializer("python-open-side", reads_depth=True)
class OpenSide:
    """Bends towards the image half that sees farther (straight without an image)."""
    defaults = {"bend_m": 0.5}

    def __init__(self, bend_m):
        self.bend_m = bend_m

    def initialize(self, obs):
        depth = obs.depth
        if depth is None:
            return straight(obs)
        seen = np.where(np.isfinite(depth), depth, 10.0)
        left, right = seen[:, : seen.shape[1] // 2].mean(), seen[:, seen.shape[1] // 2:].mean()
        return [straight(obs, self.bend_m if left > right else -self.bend_m), straight(obs)]
