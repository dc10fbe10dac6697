"""What the package's tests share: the CLI beside the package, the source tree, a work folder."""
import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("WARMSTART_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BIN = os.environ.get("WARMSTART_BIN", os.path.join(SOURCE_DIR, "build", "apps", "warmstart"))


def source(*parts):
    return os.path.join(SOURCE_DIR, *parts)


def cli(*arguments, check=True):
    """Runs the CLI; returns the CompletedProcess (text)."""
    done = subprocess.run([BIN, *map(str, arguments)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"warmstart {' '.join(map(str, arguments))}: exit {done.returncode}\n"
                             f"{done.stderr}")
    return done


def cli_json(*arguments):
    return json.loads(cli(*arguments).stdout)


@pytest.fixture
def work(tmp_path):
    return tmp_path
