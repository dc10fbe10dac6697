"""Models from PyTorch (warmstart.learning): the TorchScript export of the shipped model, loaded by
`neural` through its card, gives the built-in model's guesses; encode() is what the C++ path feeds
the network; ExpertDataset reads the `dataset` command's shards and rejects a corrupted index;
Python-written model cards load."""
import json
import os
import subprocess

import numpy as np
import pytest
import torch

import warmstart
from warmstart import learning

SOURCE_DIR = os.environ.get("WARMSTART_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BIN = os.environ.get("WARMSTART_BIN", os.path.join(SOURCE_DIR, "build", "apps", "warmstart"))
SHIPPED = os.path.join(SOURCE_DIR, "models", "neo-poles.pt")
WORLD = os.path.join(SOURCE_DIR, "examples", "problems", "poles-seed1.world.json")


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("export") / "neo-poles-ts.pt")
    card = learning.export_torchscript(SHIPPED, path)
    assert card == path[:-3] + ".json"
    return path


def observations(count=8):
    """Problems with depth images of the poles world: varied starts, headings and speeds."""
    world = warmstart.World.load(WORLD)
    rng = np.random.default_rng(3)
    out = []
    while len(out) < count:
        start = [rng.uniform(0, 25), rng.uniform(-3, 3), 2.0]
        target = [start[0] + rng.uniform(3, 7), rng.uniform(-3, 3), 2.0]
        try:
            problem = warmstart.Problem(world, start, target, map_source="depth",
                                        pose={"position": start, "yaw_rad": rng.uniform(-0.5, 0.5)},
                                        velocity=[rng.uniform(0, 2), 0, 0])
        except ValueError:  # a start inside a pole
            continue
        out.append(problem)
    return out


def to_world(observation, body_waypoints):
    """learning::WaypointsToWorld for D = 2 (the plane of the start altitude)."""
    R = observation.attitude
    p0 = observation.start["position"]
    out = []
    for x, y in body_waypoints.T:
        z = -(R[2, 0] * x + R[2, 1] * y) / R[2, 2]
        out.append((p0 + R @ np.array([x, y, z]))[:2])
    return np.array(out).T


def time_map(tau):
    return (5.0 - 0.5) / (1.0 + np.exp(-tau)) + 0.5


def test_the_export_gives_the_builtin_models_guesses(exported):
    ts = torch.jit.load(exported)
    for problem in observations():
        observation = warmstart.Observation.from_problem(problem)
        assert observation.depth is not None
        depth, inertial = learning.encode(observation)
        builtin = learning._l.builtin_outputs(SHIPPED, depth, inertial)
        with torch.no_grad():
            raw = ts(torch.from_numpy(depth), torch.from_numpy(inertial)).numpy()[0]
        # The module equals the built-in model's libtorch forward.
        np.testing.assert_allclose(raw, builtin["raw"], rtol=0, atol=1e-5)
        # `neural` on the export: the C++ TorchScript path gives the guess of the built-in
        # libtorch forward on encode()'s tensors (so encode() is what C++ feeds the network).
        guess = warmstart.solve(problem, "neural", params={"model_path": exported})
        assert guess["init_status"] == "ok" and not guess["used_fallback"]
        raw64 = builtin["raw"].astype(np.float64)
        expected_durations = np.clip(time_map(raw64[4:]), observation.min_piece_duration_s,
                                     observation.max_piece_duration_s)
        expected_waypoints = to_world(observation, raw64[:4].reshape(2, 2, order="F"))
        np.testing.assert_allclose(guess["initial_guess"]["waypoints"], expected_waypoints,
                                   rtol=0, atol=1e-5)
        np.testing.assert_allclose(guess["initial_guess"]["durations_s"], expected_durations,
                                   rtol=0, atol=1e-5)
        # The built-in `neural` runs the Eigen fast path, whose folded input normalisation
        # differs from libtorch's forward by up to ~1e-4 (docs/python.md).
        fast = warmstart.solve(problem, "neural")
        np.testing.assert_allclose(guess["initial_guess"]["waypoints"],
                                   fast["initial_guess"]["waypoints"], rtol=0, atol=5e-4)
        np.testing.assert_allclose(guess["initial_guess"]["durations_s"],
                                   fast["initial_guess"]["durations_s"], rtol=0, atol=1e-3)


def test_the_torch_module_is_the_shipped_architecture():
    net = learning.NeoNet.from_model(SHIPPED)
    card = json.load(open(os.path.join(SOURCE_DIR, "models", "neo-poles.json")))
    assert sum(p.numel() for p in net.parameters()) == card["model"]["parameter_count"]
    problem = observations(1)[0]
    depth, inertial = learning.encode(warmstart.Observation.from_problem(problem))
    with torch.no_grad():
        eager = net(torch.from_numpy(depth), torch.from_numpy(inertial)).numpy()[0]
    builtin = learning._l.builtin_outputs(SHIPPED, depth, inertial)
    np.testing.assert_allclose(eager, builtin["raw"], rtol=0, atol=1e-5)


def test_encode_gives_the_network_input_and_normalises_as_the_card_says():
    observation = warmstart.Observation.from_problem(observations(1)[0])
    depth, inertial = learning.encode(observation)
    assert depth.shape == (1, 1, 48, 64) and depth.dtype == np.float32
    assert inertial.shape == (1, 24) and inertial.dtype == np.float32
    assert depth.max() <= 6.0 and depth.min() >= 0.0
    np.testing.assert_allclose(inertial[0, 0:3], observation.body_velocity, atol=1e-6)
    np.testing.assert_allclose(inertial[0, 3:12], observation.attitude.ravel(), atol=1e-6)
    # A card whose harness normalises: (x - mean) / std and depth / scale.
    section = learning.interface_of(SHIPPED)
    section["input"]["normalization"] = {"inertial_mean": [1.0] * 24, "inertial_std": [2.0] * 24,
                                         "depth_scale_m": 3.0}
    section["input"]["depth"]["width_px"] = 32
    section["input"]["depth"]["height_px"] = 24
    small, normalised = learning.encode(observation, section)
    assert small.shape == (1, 1, 24, 32)
    np.testing.assert_allclose(normalised, (inertial - 1.0) / 2.0, atol=1e-6)
    assert small.max() <= 2.0
    with pytest.raises(ValueError, match="torchscript: input.depth.reduction"):
        section["input"]["depth"]["reduction"] = "max"
        learning.encode(observation, section)


def test_a_card_that_does_not_fit_its_module_names_the_card_and_key(exported, tmp_path):
    module = str(tmp_path / "bad.pt")
    torch.jit.load(exported).save(module)
    card = json.load(open(learning.model_card_path(exported)))
    card["torchscript"]["output"]["hypotheses"] = 2
    json.dump(card, open(learning.model_card_path(module), "w"))
    problem = observations(1)[0]
    with pytest.raises(ValueError, match=r"bad\.json: torchscript\.output: the module .* returns 7 "
                                         r"values"):
        warmstart.solve(problem, "neural", params={"model_path": module})


def test_a_python_model_card_records_the_training_and_loads(tmp_path):
    data = record_dataset(tmp_path / "data")
    net = learning.NeoNet.from_model(SHIPPED)
    module = str(tmp_path / "mine.pt")
    torch.jit.script(net).save(module)
    card_path = learning.write_model_card(module, net.interface(), data=data,
                                          training={"epochs": 0, "seed": 1}, model=net,
                                          command_line="python3 train.py --epochs 0")
    card = json.load(open(card_path))
    assert card["command_line"] == "python3 train.py --epochs 0"
    assert card["data"]["index_fnv1a64"] == data.index_hash
    assert card["model"]["parameter_count"] == 39015
    assert card["torchscript"]["output"]["piece_count"] == 3
    result = warmstart.solve(observations(1)[0], "neural", params={"model_path": module})
    assert result["init_status"] == "ok"


def record_dataset(directory):
    done = subprocess.run([BIN, "dataset", "--scene", "poles", "--seed", "101", "--world-seeds",
                           "1", "--flights", "2", "--jobs", "1", "--out", str(directory)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return learning.ExpertDataset(directory)


def test_the_expert_dataset_reads_the_shards_and_mirrors(tmp_path):
    data = record_dataset(tmp_path / "data")
    index = json.load(open(tmp_path / "data" / "index.json"))
    assert len(data) == index["sample_count"] > 0
    depth, inertial, waypoints, durations = data[0]
    assert depth.shape == (1, 48, 64) and inertial.shape == (24,)
    assert waypoints.shape == (4,) and durations.shape == (3,)
    loader = torch.utils.data.DataLoader(data, batch_size=16)
    assert next(iter(loader))[0].shape == (16, 1, 48, 64)
    mirrored = learning.ExpertDataset(tmp_path / "data", mirror=True)
    n = len(data)
    assert len(mirrored) == 2 * n
    m_depth, m_inertial, m_waypoints, m_durations = mirrored[n]
    assert torch.equal(m_depth, torch.flip(depth, dims=[2]))
    assert m_inertial[1] == -inertial[1]              # body velocity y
    assert torch.equal(m_waypoints[1::2], -waypoints[1::2])  # y of every waypoint
    assert torch.equal(m_durations, durations)
    assert torch.equal(mirrored[0][0], depth)


def test_a_corrupted_index_hash_is_rejected_naming_the_file(tmp_path):
    data = record_dataset(tmp_path / "data")
    index_path = tmp_path / "data" / "index.json"
    index = json.load(open(index_path))
    index["shards"][0]["fnv1a64"] = "0123456789abcdef"
    json.dump(index, open(index_path, "w"))
    with pytest.raises(ValueError, match="shard-00000.bin"):
        learning.ExpertDataset(tmp_path / "data")
    # The whole index against a model card's data.index_fnv1a64.
    again = record_dataset(tmp_path / "again")
    assert learning.ExpertDataset(tmp_path / "again", expected_index_hash=again.index_hash)
    with pytest.raises(ValueError, match=r"again/index\.json: index hash [0-9a-f]{16}, expected "
                                         r"0000000000000000"):
        learning.ExpertDataset(tmp_path / "again", expected_index_hash="0" * 16)
