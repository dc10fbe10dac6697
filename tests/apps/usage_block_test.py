#!/usr/bin/env python3
"""Runs every command of the README's Usage block, in order, from a clean directory holding only
the files the repository ships (examples/, benchmarks/configs/, scripts/, models/, the pure
Python of python/warmstart/, which scripts/load_runs.py loads) and a link to
the build directory, and checks that each exits 0.

A command runs as written, first with its optional [parts] left out, then with them all in (the
first of a|b alternatives; a part with a placeholder such as K/N is left out), except:
- CUT_DOWN: a long run replaced by the same command on less (each with its reason);
- CUT_CONFIGS: sweep configs the block names, cut down in the clean directory's copy;
- NOT_RUN: scripts that run for many minutes or rebuild the project; their syntax is checked
  (bash -n) and what runs them instead is named.
An entry of these tables that matches no line of the README is a failure, so they cannot go stale.

  usage_block_test.py --bin build/apps/warmstart --source . --work DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "exports"))
from export_test_support import test_arguments  # noqa: E402

CUT_DOWN = {
    "warmstart dataset --scene poles --seed 101 --world-seeds 80 --flights 960 --jobs 2 "
    "--out data/poles-train":
        ("warmstart dataset --scene poles --seed 101 --world-seeds 1 --flights 2 --jobs 2 "
         "--out data/poles-train", "960 expert flights take minutes"),
    "warmstart dataset --scene poles --seed 181 --world-seeds 20 --flights 240 --jobs 2 "
    "--out data/poles-val":
        ("warmstart dataset --scene poles --seed 181 --world-seeds 1 --flights 2 --jobs 2 "
         "--out data/poles-val", "240 expert flights take minutes"),
    "warmstart train --data data/poles-train --val-data data/poles-val --out models/my-model.pt "
    "--mirror":
        ("warmstart train --data data/poles-train --val-data data/poles-val "
         "--out models/my-model.pt --mirror --epochs 1", "the full training takes minutes"),
    "/usr/bin/python3 examples/python/train_and_compare.py --out out/train-and-compare":
        ("/usr/bin/python3 examples/python/train_and_compare.py --out out/train-and-compare "
         "--quick", "3 minutes of expert flights and training"),
    "warmstart stress --problems 10000 --seed 1 --jobs 2":
        ("warmstart stress --problems 20 --seed 1 --jobs 2", "10000 problems take minutes"),
}

NOT_RUN = {
    "warmstart report out/paper/planning out/paper/tracking out/paper/calibration-ideal-* "
    "--table calibration": "needs reproduce-paper.sh's sweeps (tests/reports/"
                           "calibration_table_test.cc covers the table)",
    "bash scripts/train-neo.sh": "about 40 min of datasets and training",
    "bash scripts/reproduce-paper.sh": "about 17 min; its commands are the lines above",
    "bash scripts/fuzz.sh": "builds with clang; scripts/test.sh (CI) runs it",
    "bash scripts/sanitize.sh": "rebuilds and reruns the suite under sanitizers",
}


def cut_neural_solves(c):
    c["world_seeds"] = c["world_seeds"][:1]
    c["solves"]["max_problems_per_flight"] = 2
    c["solves"].pop("timing", None)


def cut_cases(c):
    c["world_seeds"] = c["world_seeds"][:1]
    c["scenes"] = c["scenes"][:1]


CUT_CONFIGS = {"benchmarks/configs/neural-solves.json": cut_neural_solves,
               "benchmarks/configs/paper-cases.json": cut_cases}
SHIPPED = ["examples", "benchmarks/configs", "scripts", "models", "python/warmstart"]


def usage_lines(readme):
    """The commands of the first ```sh block after "## Usage", comments dropped."""
    text = open(readme).read()
    block = text[text.index("## Usage"):]
    block = block[block.index("```sh\n") + 6:]
    block = block[:block.index("```")]
    lines = []
    for line in block.splitlines():
        command = re.sub(r"\s+#\s.*$", "", line).strip()
        if command and not command.startswith("#"):
            lines.append(command)
    return lines


def without_options(command):
    """The command with its optional [parts] left out."""
    return re.sub(r"\s*\[[^\]]*\]", "", command).strip()


def with_options(command):
    """The command with every optional [part] in: the first of a|b alternatives; parts holding a
    placeholder (upper-case words such as K/N, SECONDS) left out."""
    def part(match):
        inner = match.group(1)
        if re.search(r"\b[A-Z]{1,}\b", inner):
            return ""
        return " " + " ".join(word.split("|")[0] for word in inner.split())
    return re.sub(r"\s*\[([^\]]*)\]", part, command).strip()


OUTPUT_FLAGS = ("-o", "--out", "--svg", "--trace", "--preview", "--csv")


def written_paths(command):
    """The files (or folders) a command is told to write: every command says `wrote PATH` on
    stderr for each (a multi-file output, such as one OMPL log per scene, names its stem)."""
    words = command.split()
    return [words[i + 1] for i, w in enumerate(words[:-1])
            if w in OUTPUT_FLAGS and not words[i + 1].startswith("-")]


def clean_directory(source, build, work):
    for part in SHIPPED:
        shutil.copytree(os.path.join(source, part), os.path.join(work, part),
                        ignore=shutil.ignore_patterns("__pycache__"))
    os.symlink(build, os.path.join(work, "build"))
    for path, cut in CUT_CONFIGS.items():
        full = os.path.join(work, path)
        with open(full) as f:
            config = json.load(f)
        cut(config)
        with open(full, "w") as f:
            json.dump(config, f, indent=2)


def main():
    args = test_arguments(__doc__)
    binary = os.path.abspath(args.bin)
    build = os.path.dirname(os.path.dirname(binary))
    clean_directory(os.path.abspath(args.source), build, args.work)
    env = dict(os.environ, PATH=os.path.dirname(binary) + os.pathsep + os.environ["PATH"],
               PYTHONPATH=os.path.join(build, "python"))  # the Python package of this build

    failures, used = [], set()
    lines = usage_lines(os.path.join(args.source, "README.md"))
    for line in lines:
        command = without_options(line)
        if command in NOT_RUN:
            used.add(command)
            script = next((w for w in command.split() if w.endswith(".sh")), None)
            if script and subprocess.run(["bash", "-n", os.path.join(args.work, script)]).returncode:
                failures.append(f"{command}: bash -n found a syntax error")
            print(f"not run: {command} ({NOT_RUN[command]})")
            continue
        if command in CUT_DOWN:
            used.add(command)
            command, why = CUT_DOWN[command]
            print(f"cut down ({why}):")
        commands = [command]
        if command == without_options(line) and with_options(line) != command:
            commands.append(with_options(line))
        for one in commands:
            print(f"run: {one}")
            result = subprocess.run(["bash", "-c", one], cwd=args.work, env=env,
                                    capture_output=True, text=True, timeout=600)
            if result.returncode != 0:
                failures.append(f"{one}: exit {result.returncode}\n{result.stderr[-1500:]}")
            for path in written_paths(one):
                if not any(l.startswith("wrote ") and os.path.splitext(path)[0] in l
                           for l in result.stderr.splitlines()):
                    failures.append(f"{one}: no 'wrote {path}' on stderr")
    for stale in (set(CUT_DOWN) | set(NOT_RUN)) - used:
        failures.append(f"the table names a command the README's Usage block no longer has: "
                        f"{stale}")
    if failures:
        print("\n".join(f"FAILED: {m}" for m in failures))
        sys.exit(1)
    print(f"usage block: {len(lines)} commands ran ({len(used)} cut down or checked only)")


if __name__ == "__main__":
    main()
