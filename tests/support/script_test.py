"""What the Python script tests share (tests/*/..._test.py run by ctest through
${WARMSTART_TEST_PYTHON}): check() collects failures instead of stopping at the first, close()
compares floats, and run() parses --source (the repository) and --work (a directory to work in:
emptied; default a temporary one, removed), runs the checks in order with the script's path and
the work directory, prints the failures and exits 1 if there are any.

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
    from script_test import check, close, run_checks
"""
import argparse
import math
import os
import shutil
import sys
import tempfile

FAILURES = []


def check(condition, message):
    if not condition:
        FAILURES.append(message)


def close(a, b, tol=1e-9):
    return a is not None and b is not None and math.isclose(a, b, rel_tol=tol, abs_tol=tol)


def run_checks(doc, script_name, checks, ok_message):
    """Runs each of `checks` as check(script_path, work_dir) and reports, then exits."""
    parser = argparse.ArgumentParser(description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--source", default=os.path.join(here, "..", ".."),
                        help="the repository (default: this one)")
    parser.add_argument("--work", help="a directory to work in (emptied; default: a temporary "
                        "one, removed)")
    args = parser.parse_args()
    script = os.path.join(os.path.abspath(args.source), "scripts", script_name)
    work = args.work or tempfile.mkdtemp(prefix=os.path.splitext(script_name)[0] + "-test.")
    if args.work:
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
    try:
        for one in checks:
            one(script, work)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)
    if FAILURES:
        print("\n".join(f"FAILED: {m}" for m in FAILURES))
        sys.exit(1)
    print(ok_message)
