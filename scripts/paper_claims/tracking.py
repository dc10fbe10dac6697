"""Tracking: position and velocity RMSE with and without the foreseeing horizon."""
from .formatting import fmt, is_number
from .paper import PAPER_TRACKING


def tracking_section(table, path, without, with_, protocol):
    cells = [c for c in table.get("cells", []) if isinstance(c, dict)]
    out = [f"## Tracking: foreseeing horizon ({with_} vs {without})\n"]
    if not cells:
        out.append(f"`{path}` has no tracking cells.\n")
        return "\n".join(out)
    labels = []
    for c in cells:
        if c.get("planner") not in labels:
            labels.append(c.get("planner"))
    if without not in labels or with_ not in labels:
        out.append(f"`{path}` has planners {', '.join(map(str, labels))}; expected "
                   f"{without!r} and {with_!r} (set --tracking-without / --tracking-with).\n")
        return "\n".join(out)
    out.append("| scene | position RMSE (m) without / with | paper | velocity RMSE (m/s) "
               "without / with | paper | late splices without / with | lower with dTf? |")
    out.append("|---|---:|---:|---:|---:|---:|---|")
    scenes = []
    for c in cells:
        if c.get("scene") not in scenes:
            scenes.append(c.get("scene"))
    held, total = 0, 0

    def get(scene, planner):
        for c in cells:
            if c.get("scene") == scene and c.get("planner") == planner:
                return c
        return {}

    for s in scenes:
        a, b = get(s, without), get(s, with_)
        pa, pb = a.get("tracking_rmse_position_m"), b.get("tracking_rmse_position_m")
        va, vb = a.get("tracking_rmse_velocity_mps"), b.get("tracking_rmse_velocity_mps")
        paper = PAPER_TRACKING.get(s)
        pp = f"{paper['without'][0]:g} / {paper['with'][0]:g}" if paper else "-"
        pv = f"{paper['without'][1]:g} / {paper['with'][1]:g}" if paper else "-"
        if all(is_number(x) for x in (pa, pb, va, vb)):
            total += 1
            ok = pb < pa and vb < va
            held += ok
            verdict = "holds" if ok else "**does not hold**" + (
                " (position)" if pb >= pa and vb < va else
                " (velocity)" if vb >= va and pb < pa else "")
        else:
            verdict = "not measured"
        out.append(f"| {s} | {fmt(pa)} / {fmt(pb)} | {pp} | {fmt(va)} / {fmt(vb)} | {pv} | "
                   f"{fmt(a.get('late_splices'), 1)} / {fmt(b.get('late_splices'), 1)} | "
                   f"{verdict} |")
    out.append("")
    out.append(f"Paper claim: with an injected 0.8 s planning delay, the foreseeing horizon "
               f"(dTf = 1 s) lowers both position and velocity tracking RMSE in every scene. "
               f"Measured: lower in {held} of {total} scenes. RMSE: each flight's root mean "
               f"square of desired minus actual position / velocity (every 0.1 s); the table "
               f"gives means over all flights of a scene and label (the tracking report has no "
               f"medians), failed flights included; flights are not paired and no significance "
               f"test is applied; late splices: replans spliced in late, count per flight, "
               f"mean. Protocol: {protocol}. Source `{path}`.\n")
    return "\n".join(out)
