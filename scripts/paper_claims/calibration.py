"""Calibration against the paper's absolute numbers (`warmstart report DIR... --table
calibration --format json`, reports/calibration_table.cc)."""
import os

from .formatting import fmt, is_number, md_cell, num
from .paper import PAPER_TRACKING


# The paper's tracking scenes: poles is the one the px4-iris vehicle's free knobs were fitted on
# (scripts/calibrate_px4_iris.py), forest and bricks are the validation.
CALIBRATION_FIT_SCENE = "poles"
CALIBRATION_TRACKING_SCENES = ["poles", "forest", "bricks"]


def profile_text(name, flights):
    """'paper-faithful (vehicle px4-iris; 360 planning, 60 tracking flights)'."""
    f = flights.get(name) if isinstance(flights.get(name), dict) else {}
    facts = ["no flight.profile"] if name == "default" else []
    facts.append("vehicle " + (", ".join(map(str, f.get("vehicle_models") or [])) or "unknown"))
    counts = [f"{f[k]:.0f} {k}" for k in ("planning", "tracking") if is_number(f.get(k))]
    if counts:
        facts.append(", ".join(counts) + " flights")
    return f"{name} ({'; '.join(facts)})"


def rmse_table(cells, profiles):
    """(table lines, in band per profile and role) of the position RMSE with the horizon on the
    tracking scenes."""
    out = []

    def cell(scene, quantity):
        for c in cells:
            if c.get("scene") == scene and c.get("quantity") == quantity:
                return c
        return None

    out.append("| scene | role | paper: position RMSE with dTf (m) | band | " +
               " | ".join(md_cell(p) for p in profiles) + " |")
    out.append("|---|---|---:|---|" + "---:|" * len(profiles))
    inside_by_profile = {p: {"fit": [], "validation": []} for p in profiles}
    for s in CALIBRATION_TRACKING_SCENES:
        role = "fit" if s == CALIBRATION_FIT_SCENE else "validation"
        c = cell(s, "position_rmse_with_m")
        paper = c.get("paper") if c else PAPER_TRACKING[s]["with"][0]
        band = (c or {}).get("band") or {}
        band_text = (f"[{fmt(band.get('low'))}, {fmt(band.get('high'))}]"
                     if is_number(band.get("low")) and is_number(band.get("high")) else "-")
        row = [s, role, fmt(num(paper)), band_text]
        for p in profiles:
            v = ((c or {}).get("values") or {}).get(p) or {}
            verdict = v.get("verdict") or "n/a"
            if is_number(v.get("value")):
                row.append(f"{fmt(v['value'])} ({verdict})")
                inside_by_profile[p][role].append(verdict == "in band")
            else:
                row.append("not measured" if c is None else "n/a")
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    return out, inside_by_profile


def band_lines(profiles, inside_by_profile):
    """Per profile, whether the fit scene and the validation scenes lie inside their bands."""
    out = []
    verdicts = []
    validation_scenes = [s for s in CALIBRATION_TRACKING_SCENES if s != CALIBRATION_FIT_SCENE]
    for p in profiles:
        fit, val = inside_by_profile[p]["fit"], inside_by_profile[p]["validation"]
        if not fit and not val:
            continue
        verdicts.append(
            f"{p}: {CALIBRATION_FIT_SCENE} (fit) " +
            (("inside" if fit[0] else "outside") if fit else "not measured") +
            f", {' and '.join(validation_scenes)} (validation) " +
            (f"{sum(val)} of {len(val)} inside" if val else "not measured"))
    if verdicts:
        out.append("Position RMSE with the foreseeing horizon against its band: " +
                   "; ".join(verdicts) + ".\n")
    return out


def calibration_note(path, table):
    """The paragraph under the table: sources, profiles, bands and which scene was fitted."""
    bands = table.get("bands") if isinstance(table.get("bands"), dict) else {}
    rule = (bands.get("rmse") or {}).get("rule") if isinstance(bands.get("rmse"), dict) else None
    labels = table.get("labels") if isinstance(table.get("labels"), dict) else {}
    with_label = labels.get("tracking_with", "NEO dTf=1")
    return (
        f"Source: `{path}` ([`{os.path.splitext(os.path.basename(path))[0]}.md`]"
        f"({os.path.splitext(os.path.basename(path))[0]}.md) has every quantity and scene: "
        "success, iterations, NEO's changes and cost on the nine planning scenes, position and "
        "velocity RMSE with and without the horizon and their ratios on the three tracking "
        "scenes). A profile is a record's config.flight.profile (\"default\": none, the ideal "
        "vehicle); a cell is inside when this project's value lies in its band (edges "
        "included; n/a cells are not counted). The RMSE here is the tracking table's: the mean "
        f"over the scene's flights (label {with_label!r}, dTf = 1 s, 0.8 s injected delay) of "
        "each flight's position RMSE, measured with the profile's tracking metric "
        "(paper-faithful: flight.tracking_metric = node, the x-y error of the node's estimate "
        "against the set-point sent; no profile: truth, the 3-D error of the true state), "
        f"against the paper's Table tracking_err; band: {rule or 'see the calibration table'}. "
        f"{CALIBRATION_FIT_SCENE.capitalize()} is the scene the px4-iris vehicle's free knobs "
        "(actuator delay, estimator noise, tick drift) were fitted on "
        "(`scripts/calibrate_px4_iris.py`, docs/sim.md), so its cell is not a test; forest and "
        "bricks were not flown by the fit and are the validation.\n")


def calibration_section(path, table):
    out = ["## Calibration against the paper's absolute numbers\n"]
    cells = [c for c in table.get("cells") or [] if isinstance(c, dict)]
    profiles = [p for p in table.get("profiles") or [] if isinstance(p, str)]
    in_band = table.get("in_band") if isinstance(table.get("in_band"), dict) else {}
    flights = table.get("flights") if isinstance(table.get("flights"), dict) else {}
    if not cells or not profiles:
        out.append(f"`{path}` has no calibration cells or profiles: not measured.\n")
        return "\n".join(out)
    for p in profiles:
        counts = in_band.get(p) if isinstance(in_band.get(p), dict) else {}
        inside, judged = counts.get("inside"), counts.get("cells")
        share = (f"{inside:.0f} of {judged:.0f} cells inside their band"
                 if is_number(inside) and is_number(judged) else "not counted")
        out.append(f"- {profile_text(p, flights)}: {share}")
    out.append("")
    rmse_lines, inside_by_profile = rmse_table(cells, profiles)
    out += rmse_lines
    out.append("")
    out += band_lines(profiles, inside_by_profile)
    out.append(calibration_note(path, table))
    return "\n".join(out)
