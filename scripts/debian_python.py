"""Runs a report script under the Python that has Debian's packages.

A `python3` first on the PATH (pyenv, conda, a virtualenv) often lacks Debian's python3-matplotlib
or python3-pandas. `require(module, package)` re-runs the script once under $PYTHON or
/usr/bin/python3 when the module is missing here, as `warmstart report --format html` picks its
interpreter, and else exits with one line naming the Debian package to install.
"""
import importlib.util
import os
import sys

_REEXEC_MARK = "WARMSTART_DEBIAN_PYTHON_TRIED"


def preferred_python():
    """$PYTHON when set, else /usr/bin/python3 when it exists, else None."""
    env = os.environ.get("PYTHON")
    if env:
        return env
    return "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else None


def require(*modules_and_packages):
    """Each argument is (module, debian_package). Returns when every module imports here."""
    missing = [(m, p) for m, p in modules_and_packages if importlib.util.find_spec(m) is None]
    if not missing:
        return
    python = preferred_python()
    here = os.path.realpath(sys.executable)
    if python and os.path.realpath(python) != here and not os.environ.get(_REEXEC_MARK):
        os.environ[_REEXEC_MARK] = "1"
        os.execv(python, [python] + sys.argv)
    names = ", ".join(m for m, _ in missing)
    packages = " ".join(p for _, p in missing)
    sys.exit(f"{os.path.basename(sys.argv[0])}: needs {names}, missing from {sys.executable}: "
             f"install it with `apt install {packages}` (or set PYTHON to a python3 that has it)")
