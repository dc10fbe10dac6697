"""The examples in examples/python/ run (in their short modes), and a Python initializer flies the
same through the CLI's --plugin as through the package."""
import json
import os
import subprocess
import sys

import warmstart
from conftest import cli_json, source

EXAMPLES = source("examples", "python")


def run_example(name, *arguments):
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *map(str, arguments)],
                          capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_my_initializer_flies_and_sweeps_against_baseline(tmp_path):
    out = run_example("my_initializer.py", "--quick", "--out", tmp_path / "sweep")
    assert "fly poles seed 1 with clearance-arc: success True" in out
    assert "Clearance arc" in out and "| all | Success Rate |" in out
    assert (tmp_path / "sweep" / "runs.jsonl").read_text().count("\n") == 2


def test_a_python_initializer_flies_the_same_through_the_cli_plugin():
    plugin = os.path.join(EXAMPLES, "my_initializer.py")
    from_cli = cli_json("--plugin", plugin, "fly", "--scene", "forest", "--seed", 2,
                        "--initializer", "clearance-arc", "--params", '{"offsets": 5}', "--json")
    import importlib.util
    spec = importlib.util.spec_from_file_location("my_initializer", plugin)
    if "clearance-arc" not in {e["name"] for e in warmstart.initializers()}:
        spec.loader.exec_module(importlib.util.module_from_spec(spec))
    record = warmstart.fly(scene="forest", seed=2, initializer="clearance-arc",
                           params={"offsets": 5})["record"]
    strip = warmstart._core.without_wall_clock_fields
    assert strip(record) == strip(from_cli)
    assert {r["init_status"] for r in record["replan_log"]} == {"ok"}


def test_train_and_compare_runs_end_to_end_in_its_quick_mode(tmp_path):
    out = run_example("train_and_compare.py", "--quick", "--out", tmp_path / "tac")
    for step in ("1. dataset:", "2. trained:", "3. exported", "4. solves sweep:",
                 "5. against Baseline:"):
        assert step in out
    assert "PyTorch NEO (both accepted, primary): iterations" in out
    card = json.loads((tmp_path / "tac" / "pytorch-neo.json").read_text())
    assert card["trainer"] == "python" and "train_and_compare.py" in card["command_line"]
    assert card["data"]["index_fnv1a64"] and card["training"]["best_epoch"] >= 1
    # The sweep flew the exported module as `neural`: its records name the model file.
    runs = (tmp_path / "tac" / "solves" / "runs.jsonl").read_text()
    assert "pytorch-neo.pt" in runs
