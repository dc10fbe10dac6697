#!/usr/bin/env python3
"""Bring a PyTorch network to the harness, end to end, in under 5 minutes on 2 cores:

  PYTHONPATH=build/python /usr/bin/python3 examples/python/train_and_compare.py [--out DIR] [--quick]

1. records a small expert dataset with the `dataset` command (the multi-start expert flown
   through poles worlds 101.., and a validation set from worlds 181..: seeds disjoint from the
   comparison's worlds 1..);
2. trains a small network in PyTorch (warmstart.learning.NeoNet, the built-in architecture,
   randomly initialised) on it, keeping the epoch with the lowest validation loss;
3. exports it as TorchScript with its model card (command, data, training);
4. runs a solves sweep (problems recorded from expert flights through worlds 1..) with it as
   `neural` (params model_path) beside Baseline (`uniform`);
5. prints its iteration and time change against Baseline (the `report --table solves` rows).

--quick: a few flights and epochs (the tests); the network is then not worth comparing.
"""
import argparse
import os
import sys
import time

import numpy as np
import torch

import warmstart
from warmstart import learning

HERE = os.path.dirname(os.path.abspath(__file__))
SHIPPED_MODEL = os.path.join(HERE, "..", "..", "models", "neo-poles.pt")


def record_dataset(out_dir, first_world, worlds, flights):
    """`warmstart dataset` in this process (the CLI's own code and defaults)."""
    if os.path.exists(os.path.join(out_dir, "index.json")):
        return
    code, _, err = warmstart._core.run_cli([
        "dataset", "--scene", "poles", "--seed", str(first_world), "--world-seeds", str(worlds),
        "--flights", str(flights), "--jobs", "2", "--out", out_dir])
    if code != 0:
        sys.exit(f"dataset failed: {err.strip()}")


def duration_seconds(taus, low_s, high_s):
    """The built-in network's duration map: T = (high - low) / (1 + e^-tau) + low."""
    return (high_s - low_s) * torch.sigmoid(taus) + low_s


def loss_of(net, batch, low_s, high_s):
    depth, inertial, waypoints, durations = batch
    out = net(depth, inertial)
    split = waypoints.shape[1]
    predicted_s = duration_seconds(out[:, split:], low_s, high_s)
    return torch.nn.functional.mse_loss(out[:, :split], waypoints) + \
        torch.nn.functional.mse_loss(predicted_s, durations)


def normalization_of(data):
    """Inertial mean and std of the training inputs (std floored: some entries are constant)."""
    inertial = data.inertial.numpy().astype(np.float64)
    return {"inertial_mean": inertial.mean(axis=0).tolist(),
            "inertial_std": np.maximum(inertial.std(axis=0), 1e-2).tolist(),
            "depth_scale_m": float(data.meta["depth"]["max_range_m"])}


def train(train_data, val_data, epochs, seed):
    torch.manual_seed(seed)
    config = dict(learning.NeoNet.from_model(SHIPPED_MODEL).config)  # the shipped architecture
    config["depth_input"] = train_data.meta["depth"]
    net = learning.NeoNet(config)  # fresh, random weights
    net.set_normalization(normalization_of(train_data))
    low_s, high_s = config["min_piece_duration_s"], config["max_piece_duration_s"]
    loader = torch.utils.data.DataLoader(train_data, batch_size=64, shuffle=True)
    optimizer = torch.optim.Adam(net.parameters(), lr=2e-3)
    best, history = None, []
    for epoch in range(1, epochs + 1):
        net.train()
        total = 0.0
        for batch in loader:
            optimizer.zero_grad()
            loss = loss_of(net, batch, low_s, high_s)
            loss.backward()
            optimizer.step()
            total += float(loss) * batch[0].shape[0]
        net.eval()
        with torch.no_grad():
            val = float(loss_of(net, (val_data.depth, val_data.inertial, val_data.waypoints,
                                      val_data.durations), low_s, high_s))
        history.append({"epoch": epoch, "train_loss": total / len(train_data), "val_loss": val})
        if best is None or val < best[0]:
            best = (val, epoch, {k: v.clone() for k, v in net.state_dict().items()})
    net.load_state_dict(best[2])
    net.eval()
    return net, {"epochs": history, "best_epoch": best[1], "best_val_loss": best[0],
                 "seed": seed, "optimizer": "adam lr 2e-3 batch 64",
                 "loss": "MSE(waypoints, m) + MSE(durations, s)"}


def solves_config(model_path, world_seeds, problems_per_flight):
    return {"schema": "warmstart.sweep/1", "name": "train-and-compare", "experiment": "solves",
            "scenes": ["poles"], "world_seeds": world_seeds, "flight": {"retry": "paper"},
            "solves": {"source_planner": {"initializer": "multistart", "label": "Expert"},
                       "max_problems_per_flight": problems_per_flight},
            "planners": [{"initializer": "uniform", "label": "Baseline"},
                         {"initializer": "neural", "label": "PyTorch NEO",
                          "params": {"model_path": model_path}}]}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default="out/train-and-compare")
    parser.add_argument("--quick", action="store_true", help="a few flights and epochs")
    args = parser.parse_args()
    began = time.monotonic()
    os.makedirs(args.out, exist_ok=True)
    train_dir, val_dir = os.path.join(args.out, "data-train"), os.path.join(args.out, "data-val")
    record_dataset(train_dir, 101, 2 if args.quick else 80, 2 if args.quick else 320)
    record_dataset(val_dir, 181, 1 if args.quick else 20, 1 if args.quick else 40)
    train_data = learning.ExpertDataset(train_dir, mirror=True)
    val_data = learning.ExpertDataset(val_dir)
    print(f"1. dataset: {len(train_data)} training samples (mirrored), {len(val_data)} "
          f"validation ({time.monotonic() - began:.0f} s)")

    net, training = train(train_data, val_data, epochs=2 if args.quick else 60, seed=1)
    print(f"2. trained: best epoch {training['best_epoch']}, validation loss "
          f"{training['best_val_loss']:.4f} ({time.monotonic() - began:.0f} s)")

    model_path = os.path.abspath(os.path.join(args.out, "pytorch-neo.pt"))
    torch.jit.save(torch.jit.script(net), model_path)
    card = learning.write_model_card(model_path, net, data=train_data, validation=val_data,
                                     training=training, model=net)
    print(f"3. exported {model_path} and its card {card}")

    sweep_dir = os.path.join(args.out, "solves")
    config = solves_config(model_path, [1] if args.quick else list(range(1, 21)),
                           2 if args.quick else 5)
    warmstart.sweep(config, sweep_dir, jobs=2, resume=True)
    table = warmstart.report(sweep_dir, table="solves")
    print(f"4. solves sweep: {sweep_dir} ({time.monotonic() - began:.0f} s)")
    print("5. against Baseline:")
    for line in summary_lines(table):
        print("   " + line)
    print(f"wall time {time.monotonic() - began:.0f} s")
    return 0


def summary_lines(markdown):
    """From `report --table solves`: each planner's iterations and total time, and the network's
    paired changes against Baseline (the primary row: problems both solved acceptably)."""
    lines, header = [], None
    for line in markdown.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[:2] == ["Scene", "Planner"]:
            header = cells
            continue
        if header is None or len(cells) != len(header) or cells[0].startswith("---"):
            continue
        row = dict(zip(header, cells))
        if "Iterations vs Baseline" in row and row["Planner"].endswith("(both accepted, primary)"):
            lines.append(f"{row['Planner']}: iterations {row['Iterations vs Baseline']}, "
                         f"total time {row['Total time vs Baseline']}")
        elif "Total time (ms) [95% CI] (median)" in row:
            lines.append(f"{row['Planner']}: iterations {row['Iterations [95% CI] (median)']}, "
                         f"total time {row['Total time (ms) [95% CI] (median)']} ms")
    return lines


if __name__ == "__main__":
    sys.exit(main())
