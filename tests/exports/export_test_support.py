"""What the export tests share: running the CLI, and sweep configs cut from the shipped ones."""
import json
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
