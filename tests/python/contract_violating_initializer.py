"""A Python initializer that breaks the contract (durations beyond the optimizer's bounds): the
suite must fail on it (tests/python/CMakeLists.txt, initializer_contract.python_detects)."""
import numpy as np

import warmstart


@warmstart.initializer("python-too-slow", reads_depth=False)
class TooSlow:
    def initialize(self, obs):
        a = np.asarray(obs.start["position"][:obs.D])
        waypoints = np.repeat(a[:, None], obs.M - 1, axis=1)
        return waypoints, np.full(obs.M, obs.max_piece_duration_s * 2)
