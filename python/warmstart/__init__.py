"""warmstart from Python: worlds, depth images, maps, solves, flights, sweeps and reports, and
initializers written in Python (docs/python.md).

  import warmstart
  world = warmstart.World.generate("poles", seed=1)
  result = warmstart.fly(scene="poles", seed=1, initializer="uniform")
  result["record"]["success"], result["flown"]["position"].shape

Names and defaults follow the CLI's and the config files'. Bad input raises ValueError with the
CLI's message (file, key, expectation); other failures RuntimeError. Every call that runs longer
than a microsecond releases the GIL.
"""
import os as _os

from . import _core
from ._core import (Map, Observation, Problem, World, fly, initializers, load_plugin,
                    render_depth, solve)
from .runs import load_runs, read_records

__version__ = _core.__version__
__all__ = ["Map", "Observation", "Problem", "World", "fly", "initializer", "initializers",
           "load_plugin", "load_runs", "read_records", "render_depth", "report", "solve",
           "sweep", "__version__"]

Observation.from_problem = staticmethod(_core.observation_of)


def initializer(name, reads_depth=True, summary="", defaults=None):
    """Registers a class as the initializer `name`:

      @warmstart.initializer("straight", reads_depth=False)
      class Straight:
          defaults = {"stretch": 1.0}          # its params, overridable by a sweep's "params"
          def __init__(self, stretch=1.0): ...
          def initialize(self, observation):   # a warmstart.Observation
              return waypoints, durations       # D x (M-1) and M arrays (or a list of pairs)

    The class is made with its params (cls(**params)) once per flight or solve. An exception,
    NaN or a wrong shape in initialize() is a failed initializer: the planner falls back to the
    uniform guess and the flight goes on, as for C++ initializers.
    """
    def register(cls):
        if not callable(getattr(cls, "initialize", None)):
            raise TypeError(f"initializer {name!r}: {cls.__name__} has no initialize(observation)")
        params = dict(getattr(cls, "defaults", {}) if defaults is None else defaults)
        doc = (cls.__doc__ or "").strip().splitlines()
        _core.register_initializer(name, cls, reads_depth, summary or (doc[0] if doc else ""),
                                   params)
        return cls
    return register


def sweep(config, out, jobs=2, resume=False, shard="1/1"):
    """Runs a sweep (a warmstart.sweep/1 file, or the same as a dict) into the directory `out`,
    as `warmstart sweep CONFIG --out OUT --jobs J [--resume] [--shard K/N]`; returns its summary.
    Runs go on `jobs` threads: each holds the GIL only inside a Python initializer's call."""
    if isinstance(config, _os.PathLike):
        config = _os.fspath(config)
    return _core.sweep(config, _os.fspath(out), jobs=jobs, resume=resume, shard=shard)


def report(out, table=None, format=None, output=None, allow_mixed=False, **options):
    """The text of `warmstart report OUT... --table T --format F` (out: one directory or a list);
    further options by their flag names with '_' for '-' (reference="uniform", cases=5).
    With output, writes that file as well and returns the text it printed."""
    directories = [out] if isinstance(out, (str, _os.PathLike)) else list(out)
    arguments = ["report"] + [_os.fspath(d) for d in directories]
    for flag, value in (("table", table), ("format", format), ("output", output)):
        if value is not None:
            arguments += [f"--{flag}", _os.fspath(value)]
    for key, value in options.items():
        arguments += ["--" + key.replace("_", "-"), str(value)]
    if allow_mixed:
        arguments.append("--allow-mixed")
    code, stdout, stderr = _core.run_cli(arguments)
    if code != 0:
        errors = [line[len("error: "):] for line in stderr.splitlines() if line.startswith("error: ")]
        message = "\n".join(errors) or stderr.strip() or f"warmstart report exited {code}"
        raise (ValueError if code == 2 else RuntimeError)(message)
    return stdout
