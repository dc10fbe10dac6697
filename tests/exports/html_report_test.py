#!/usr/bin/env python3
"""`warmstart report --format html` in a real browser: a 6-flight sweep (quick.json cut to 2
scenes x 1 world seed) is reported as HTML, and headless Chromium loads the page. Checks: the
page is self-contained (no external script or stylesheet), every scene and planner is in the
rendered DOM, plotly drew every figure, the console shows no script error; a screenshot is
written to the work directory. Exits 77 (ctest: skipped) saying so when no browser can start.

  html_report_test.py --bin build/apps/warmstart --source . --work DIR
"""
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from export_test_support import cut_config, run, test_arguments, two_scenes_one_seed  # noqa: E402

SKIP = 77


def browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def headless(chrome, *args):
    return subprocess.run([chrome, "--headless", "--no-sandbox", "--disable-gpu",
                           "--disable-dev-shm-usage", "--hide-scrollbars",
                           "--enable-logging=stderr", "--v=0", "--virtual-time-budget=20000",
                           *args], capture_output=True, text=True, timeout=180)


def main():
    args = test_arguments(__doc__)
    config_path = os.path.join(args.work, "html.json")
    config = cut_config(os.path.join(args.source, "benchmarks/configs/quick.json"), config_path,
                        "html", two_scenes_one_seed)
    sweep = os.path.join(args.work, "sweep")
    run(args.bin, "sweep", config_path, "--out", sweep, "--jobs", "2")
    page = os.path.join(args.work, "report.html")
    run(args.bin, "report", sweep, "--format", "html", "-o", page)
    with open(page) as f:
        text = f.read()
    failures = []
    if re.search(r"<(script|link)[^>]+(src|href)=[\"']?(https?:)?//", text):
        failures.append("the page loads a script or stylesheet from the network")
    scenes, planners = config["scenes"], [p["label"] for p in config["planners"]]

    chrome = browser()
    if chrome is None:
        print("SKIPPED: no browser found (chromium, chromium-browser, google-chrome); "
              "scripts/install-deps.sh installs Debian's chromium")
        sys.exit(SKIP)
    url = "file://" + os.path.abspath(page)
    dom = headless(chrome, "--dump-dom", url)
    if dom.returncode != 0 and not dom.stdout.strip():
        print(f"SKIPPED: {chrome} could not start (exit {dom.returncode}):\n{dom.stderr[-1500:]}")
        sys.exit(SKIP)
    html = dom.stdout
    for scene in scenes:
        if f'id="scene-{scene}"' not in html:
            failures.append(f"scene {scene} is not in the rendered page")
    for planner in planners:
        if planner not in html:
            failures.append(f"planner {planner} is not in the rendered page")
    figures = text.count('class="plotly-graph-div"')
    drawn = html.count('class="main-svg"')
    if figures < 3 + len(scenes) or drawn < figures:
        failures.append(f"{figures} figure divs, {drawn} plotly SVG layers drawn")
    errors = [line for line in dom.stderr.splitlines()
              if "CONSOLE" in line and ("Uncaught" in line or "Error" in line)]
    if errors:
        failures.append("console errors:\n  " + "\n  ".join(errors[:10]))
    shot = os.path.join(args.work, "report.png")
    headless(chrome, f"--screenshot={shot}", "--window-size=1280,1800", url)
    if not os.path.exists(shot) or os.path.getsize(shot) < 10000:
        failures.append("no screenshot")
    if failures:
        print("\n".join(f"FAILED: {m}" for m in failures))
        sys.exit(1)
    print(f"html: {figures} figures drawn in {chrome}, {len(scenes)} scenes, "
          f"{len(planners)} planners, no console errors; screenshot {shot}")


if __name__ == "__main__":
    main()
