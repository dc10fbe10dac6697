"""What the export tests share: running the CLI, and sweep configs cut from the shipped ones."""
import argparse
import json
import os
import shutil
import subprocess
import sys


def run(*args):
    """Runs a command; exits with its stderr's tail when it fails."""
    result = subprocess.run(list(args), capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{' '.join(args)} exited {result.returncode}:\n{result.stderr[-2000:]}")
    return result.stdout


def cut_config(source, path, name, edit):
    """Writes the sweep config `source`, renamed to `name` and changed by edit(config), to path."""
    with open(source) as f:
        config = json.load(f)
    config["name"] = name
    edit(config)
    with open(path, "w") as f:
        json.dump(config, f, indent=2)
    return config


def two_scenes_one_seed(config):
    """quick.json cut to its first 2 scenes and first world seed: 6 flights."""
    config.update(scenes=config["scenes"][:2], world_seeds=config["world_seeds"][:1])


def test_arguments(doc):
    """--bin (the warmstart binary), --source (the repository) and --work (a directory, emptied)."""
    parser = argparse.ArgumentParser(description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    return args
