"""Initializers written in Python: in the registry, flown, solved and swept like C++ ones; a
misbehaving one is recorded as a failed initializer and the flight and sweep go on; sweeps run
flights on several threads at once; the GIL is released while C++ works."""
import json
import threading
import time

import numpy as np
import pytest

import warmstart
from conftest import source

POLES = source("examples", "problems", "poles.json")


def straight_guess(obs, stretch=1.0):
    a = obs.start["position"][:obs.D]
    b = obs.target["position"][:obs.D]
    m = obs.M
    waypoints = np.stack([a + (b - a) * (i + 1) / m for i in range(m - 1)], axis=1) \
        if m > 1 else np.zeros((obs.D, 0))
    total_s = np.linalg.norm(b - a) / obs.max_speed_mps * stretch
    per_piece = np.clip(total_s / m, obs.min_piece_duration_s, obs.max_piece_duration_s)
    return waypoints, np.full(m, per_piece)


CALLS = []  # (thread ident, time) of every call of "py-timed"


@warmstart.initializer("py-straight", reads_depth=False)
class Straight:
    """The straight line from start to target at the speed limit."""
    defaults = {"stretch": 1.0}

    def __init__(self, stretch):
        self.stretch = stretch

    def initialize(self, obs):
        return straight_guess(obs, self.stretch)


@warmstart.initializer("py-timed", reads_depth=True)
class Timed:
    def initialize(self, obs):
        CALLS.append((threading.get_ident(), time.monotonic()))
        assert obs.depth is not None and obs.depth.dtype == np.float32
        return straight_guess(obs)


@warmstart.initializer("py-raises", reads_depth=False)
class Raises:
    def initialize(self, obs):
        raise RuntimeError("deliberately broken")


@warmstart.initializer("py-nan", reads_depth=False)
class ReturnsNan:
    def initialize(self, obs):
        waypoints, durations = straight_guess(obs)
        return waypoints * np.nan, durations


@warmstart.initializer("py-wrong-shape", reads_depth=False)
class WrongShape:
    def initialize(self, obs):
        return np.zeros((obs.D + 1, obs.M)), np.ones(obs.M)


def test_python_initializers_are_in_the_registry_with_their_defaults():
    entries = {e["name"]: e for e in warmstart.initializers()}
    assert entries["py-straight"]["defaults"] == {"stretch": 1.0}
    assert "Python" in entries["py-straight"]["summary"]
    assert "uniform" in entries


def test_a_python_initializer_solves_and_its_time_includes_the_call():
    result = warmstart.solve(warmstart.Problem.load(POLES), "py-straight", params={"stretch": 1.2})
    assert result["init_status"] == "ok" and not result["used_fallback"]
    assert result["record"]["init_metrics"]["python_call_ms"] > 0
    assert result["accepted"]


@pytest.mark.parametrize("name, message", [("py-raises", "deliberately broken"),
                                           ("py-nan", "NaN"),
                                           ("py-wrong-shape", "expected D x (M-1)")])
def test_a_misbehaving_initializer_is_a_failed_initializer(name, message):
    result = warmstart.solve(warmstart.Problem.load(POLES), name)
    assert result["init_status"] == "failed"
    assert result["used_fallback"]
    assert message in result["record"]["init_message"]
    flight = warmstart.fly(scene="poles", seed=1, initializer=name)["record"]
    statuses = {r["init_status"] for r in flight["replan_log"]}
    assert statuses == {"failed"}
    assert flight["replans"] > 0


def sweep_config(name, planners, seeds=(1,)):
    return {"schema": "warmstart.sweep/1", "name": name, "scenes": ["poles"],
            "world_seeds": list(seeds), "planners": planners}


def records(out):
    return [json.loads(line) for line in open(out / "runs.jsonl")]


def test_a_sweep_with_a_misbehaving_initializer_goes_on(tmp_path):
    config = sweep_config("misbehaving", [{"initializer": "py-raises", "label": "broken"},
                                          {"initializer": "py-straight", "label": "straight",
                                           "params": {"stretch": 1.1}}], seeds=(1, 2))
    summary = warmstart.sweep(config, tmp_path / "s", jobs=2)
    assert summary["ran"] == 4 and summary["errors"] == 0
    by_planner = {}
    for r in records(tmp_path / "s"):
        by_planner.setdefault(r["planner"], []).append(r)
    assert len(by_planner["broken"]) == len(by_planner["straight"]) == 2
    for r in by_planner["broken"]:
        assert {x["init_status"] for x in r["replan_log"]} == {"failed"}
    # Resumed: nothing runs again, nothing is lost.
    again = warmstart.sweep(config, tmp_path / "s", jobs=2, resume=True)
    assert again["ran"] == 0 and again["skipped"] == 4
    assert len(records(tmp_path / "s")) == 4


def test_sweeps_fly_python_initializers_on_two_threads_at_once(tmp_path):
    CALLS.clear()
    config = sweep_config("two-at-once", [{"initializer": "py-timed", "label": "timed"}],
                          seeds=(1, 2, 3, 4))
    summary = warmstart.sweep(config, tmp_path / "s", jobs=2)
    assert summary["ran"] == 4 and summary["errors"] == 0
    threads = {ident for ident, _ in CALLS}
    assert len(threads) == 2, "jobs=2 runs flights on two worker threads"
    # Calls from the two threads interleave in time: flights ran at the same time.
    spans = [(min(t for i, t in CALLS if i == ident), max(t for i, t in CALLS if i == ident))
             for ident in threads]
    (a0, a1), (b0, b1) = spans
    assert a0 < b1 and b0 < a1
    # The same flights one at a time give the same records.
    warmstart.sweep(config, tmp_path / "one", jobs=1)
    strip = warmstart._core.without_wall_clock_fields
    by_key = {r["key"]: strip(r) for r in records(tmp_path / "one")}
    for r in records(tmp_path / "s"):
        assert strip(r) == by_key[r["key"]]


def test_the_gil_is_released_while_solving():
    """Each solve holds the GIL only to enter and leave C++: two threads' solves overlap in time.
    (Were it held through a solve, no two solves could overlap.)"""
    problem = warmstart.Problem.load(POLES)
    spans = {"a": [], "b": []}

    def solve_many(label):
        for _ in range(30):
            begun = time.monotonic()
            warmstart.solve(problem, "multistart")
            spans[label].append((begun, time.monotonic()))

    threads = [threading.Thread(target=solve_many, args=(k,)) for k in spans]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    overlapping = sum(1 for a0, a1 in spans["a"] for b0, b1 in spans["b"] if a0 < b1 and b0 < a1)
    assert overlapping > 0
