"""The same solve and the same flight from Python and from the CLI give the same records (timings
aside); bad input raises ValueError with the CLI's message."""
import json

import numpy as np
import pytest

import warmstart
from conftest import cli, cli_json, source

POLES = source("examples", "problems", "poles.json")
SOLVE_TIMING_KEYS = ("init_time_ms", "opt_time_ms", "total_time_ms", "init_cpu_ms", "opt_cpu_ms",
                     "init_metrics")


def without_solve_timings(record):
    """The record without what measures time: its times and every nested "..._ms" key."""
    def strip(value):
        if isinstance(value, dict):
            return {k: strip(v) for k, v in value.items()
                    if k not in SOLVE_TIMING_KEYS and not k.endswith("_ms")}
        if isinstance(value, list):
            return [strip(v) for v in value]
        return value
    return strip(record)


def test_version_is_the_clis():
    assert cli("--version").stdout.strip() == "warmstart " + warmstart.__version__


@pytest.mark.parametrize("initializer", ["uniform", "astar", "multistart"])
def test_a_solve_gives_the_clis_record(initializer):
    from_cli = cli_json("solve", "--problem", POLES, "--initializer", initializer, "--seed", 3,
                        "--json")
    result = warmstart.solve(warmstart.Problem.load(POLES), initializer, seed=3)
    assert without_solve_timings(result["record"]) == without_solve_timings(from_cli)
    assert result["iterations"] == from_cli["iterations"]
    assert result["cost"] == from_cli["cost"]
    waypoints = np.array(from_cli["solution"]["waypoints"]).T
    np.testing.assert_array_equal(result["solution"]["waypoints"], waypoints)
    assert result["samples"]["position"].shape == (len(from_cli["samples"]), 3)


def test_a_depth_map_problem_gives_the_clis_record(tmp_path):
    problem = json.load(open(POLES))
    problem["map_source"] = "depth"
    problem["world_file"] = source("examples", "problems", problem["world_file"]) \
        if "world_file" in problem else None
    problem = {k: v for k, v in problem.items() if v is not None}
    path = tmp_path / "depth.json"
    path.write_text(json.dumps(problem))
    from_cli = cli_json("solve", "--problem", path, "--json")
    result = warmstart.solve(warmstart.Problem.load(str(path)))
    assert without_solve_timings(result["record"]) == without_solve_timings(from_cli)


def test_a_problem_built_in_python_solves_like_its_file(tmp_path):
    world = warmstart.World.generate("poles", seed=2)
    problem = warmstart.Problem(world, start=[0, 0, 2], target={"position": [6, 0.5, 2]},
                                pieces=3, dimension=2)
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"schema": "warmstart.problem/1", "world": world.to_json(),
                                "start": {"position": [0, 0, 2]},
                                "target": {"position": [6, 0.5, 2]}}))
    from_cli = json.loads(cli("solve", "--problem", path, "--json", check=False).stdout)
    result = warmstart.solve(problem)
    assert result["iterations"] == from_cli["iterations"]
    assert result["cost"] == from_cli["cost"]


@pytest.mark.parametrize("initializer", ["uniform", "astar"])
def test_a_flight_gives_the_clis_record(initializer):
    from_cli = cli_json("fly", "--scene", "poles", "--seed", 4, "--initializer", initializer,
                        "--run-seed", 2, "--json")
    result = warmstart.fly(scene="poles", seed=4, initializer=initializer, run_seed=2)
    strip = warmstart._core.without_wall_clock_fields
    assert strip(result["record"]) == strip(from_cli)
    flown = result["flown"]
    assert flown["position"].shape == (len(flown["t_s"]), 3)
    assert result["desired"]["position"].shape == flown["position"].shape


def test_a_flight_config_dict_is_the_config_file(tmp_path):
    config = {"flight": {"profile": "paper-faithful"}, "optimizer": {"max_iterations": 50}}
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config))
    from_cli = cli_json("fly", "--scene", "forest", "--seed", 1, "--config", path, "--json")
    result = warmstart.fly(scene="forest", seed=1, config=config)
    strip = warmstart._core.without_wall_clock_fields
    assert strip(result["record"]) == strip(from_cli)


def cli_error(*arguments):
    done = cli(*arguments, check=False)
    assert done.returncode == 2, done.stderr
    return done.stderr.strip().splitlines()[-1][len("error: "):]


def test_bad_input_raises_value_error_with_the_clis_message(tmp_path):
    with pytest.raises(ValueError) as raised:
        warmstart.solve(warmstart.Problem.load(POLES), "uniform", params={"bogus": 1})
    assert "bogus" in str(raised.value)
    with pytest.raises(ValueError) as raised:
        warmstart.World.generate("polse", seed=1)
    assert str(raised.value) == cli_error("world", "generate", "--scene", "polse", "--seed", 1, "-o",
                                          tmp_path / "w.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": "warmstart.problem/1", "start": {"position": [0, 0]}}')
    with pytest.raises(ValueError) as raised:
        warmstart.Problem.load(str(bad))
    assert str(raised.value) == cli_error("solve", "--problem", bad)
    with pytest.raises(ValueError) as raised:
        warmstart.fly(scene="poles", config={"flight": {"retri": "paper"}})
    assert 'did you mean "retry"' in str(raised.value)
    with pytest.raises(ValueError) as raised:
        warmstart.solve(warmstart.Problem.load(POLES), "nope")
    # The known names differ by the Python initializers other tests registered.
    from_cli = cli_error("solve", "--problem", POLES, "--initializer", "nope")
    for message in (str(raised.value), from_cli):
        assert message.startswith('unknown initializer "nope" (known: astar, ')
        assert message.endswith("is it from a plugin? pass --plugin LIB")


def test_worlds_maps_and_depth():
    world = warmstart.World.load(source("examples", "worlds", "depot.world"),
                                 model_path=[source("examples", "worlds", "models")])
    stats = world.stats()
    assert stats["schema"] == "warmstart.world-stats/1"
    assert stats["obstacle_count"] == len(world.obstacles) > 0
    image = warmstart.render_depth(world, [0, 0, 2], 0.0, camera={"width_px": 64, "height_px": 48})
    assert image.shape == (48, 64) and image.dtype == np.float32
    known = warmstart.Map.from_world(world)
    assert known.esdf.shape == known.occupancy.shape
    seen = warmstart.Map.from_depth(world, [{"position": [0, 0, 2], "yaw_rad": 0.0}])
    assert (seen.occupancy == 1).any()
    points = np.array([[1.0, 0.0, 2.0], [2.0, 1.0, 2.0]])
    assert known.distance(points).shape == (2,)


def test_a_solve_on_a_given_map_and_the_observations_esdf_grid():
    problem = warmstart.Problem.load(POLES)
    world = warmstart.World.load(source("examples", "problems", json.load(open(POLES))["world_file"]))
    observation = warmstart.Observation.from_problem(problem)
    grid = observation.esdf_grid
    assert grid["distances"].ndim == 2 and grid["resolution_m"] > 0
    # The distance at a cell centre is that cell's grid value.
    j, i = 7, 11
    centre = grid["origin_m"] + (np.array([i, j, 0]) + 0.5) * grid["resolution_m"]
    centre[2] = observation.start["position"][2]
    assert observation.esdf(centre[None, :])[0] == pytest.approx(grid["distances"][j, i], abs=1e-6)
    # The world's known map, given, is the problem's own: the same solve.
    same = warmstart.solve(problem, "uniform", map=warmstart.Map.from_world(world))
    assert same["record"]["map_source"] == "given"
    assert same["iterations"] == warmstart.solve(problem, "uniform")["iterations"]
    seen = warmstart.Map.from_depth(world, [{"position": [0, 0, 2], "yaw_rad": 0.0}])
    assert warmstart.solve(problem, "uniform", map=seen)["record"]["map_policy"] == \
        seen.unknown_policy
