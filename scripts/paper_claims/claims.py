"""The claims table: claim | paper | measured here | verdict, on the planning report's row "all"."""
import sys

from .formatting import NAN, fmt, fmt_p, is_number, md_cell, mean, pct
from .paired import change_text, ci_text, paired, success_pairs
from .paper import PAPER, PAPER_SCENES, paper_change
from .planning_report import definitions, mean_median, success_of, success_text
from .verdicts import (CONSISTENT, INCONCLUSIVE, bar_verdict, rival_verdict, scene_success,
                       success_equivalence, success_verdict_of, value_verdict, worst_scene)


def all_rows(pl, ref, cand):
    """The pooled rows "all" of the reference and the candidate; exits when one is missing or
    the report compares against another reference."""
    ref_all, cand_all = pl.cell("all", ref), pl.cell("all", cand)
    if ref_all is None or cand_all is None:
        missing = [name for name, c in ((ref, ref_all), (cand, cand_all)) if c is None]
        sys.exit(f"{pl.path}: no \"all\" row for {', '.join(missing)} "
                 f"(planners in the report: {', '.join(map(str, pl.planners))})")
    if pl.reference != ref:
        sys.exit(f"{pl.path}: the report's paired comparisons are against {pl.reference!r}, "
                 f"not {ref!r}; rerun `warmstart report DIR --table planning --format json "
                 f"--reference {ref}` (or pass --reference {pl.reference})")
    return ref_all, cand_all


def measured_change(ref_all, cand_all, ref, cand, key, unit, digits):
    """Primary change with interval and p; the secondary beside it; means (medians)."""
    p, s = paired(cand_all, key, "completed"), paired(cand_all, key, "all")
    primary = (f"primary (both completed, {p.pairs} paired flights in {p.clusters} "
               f"clusters, deff {fmt(p.deff, 2)}): {pct(p.rc)} {ci_text(p)}, permutation "
               f"p = {fmt_p(p.p)} (Wilcoxon p = {fmt_p(p.w)})")
    secondary = (f"secondary (all {s.pairs} paired flights, failures included): "
                 f"{pct(s.rc)} {ci_text(s)}, p = {fmt_p(s.p)}")
    metric_key = {"iterations_vs_reference": "iterations",
                  "replan_time_vs_reference": "replan_time_ms",
                  "cost_vs_reference": "trajectory_cost"}[key]
    means = (f"mean (median) over successful flights {ref} "
             f"{mean_median(ref_all, metric_key, digits)} -> {cand} "
             f"{mean_median(cand_all, metric_key, digits)}{unit}")
    return p, primary, f"{primary}; {secondary}; {means}"


def success_claim(pl, ref, cand, alpha, tolerance, ref_all, cand_all):
    """(measured text, equivalence margin, TOST verdict, per-scene comparison, scenes compared,
    per-scene counts text) of the same-success claim."""
    # Success: the rates, McNemar (pairs as independent), the TOST interval (clusters counted).
    sp = success_pairs(cand_all)
    pairs, plus, minus, mc_p, _ = sp if sp else (0, 0, 0, NAN, NAN)
    eq = success_equivalence(cand_all)
    per_scene = scene_success(pl, ref, cand, alpha)
    n_scenes = len(pl.real_scenes()) - len(per_scene["missing"])
    scene_counts = (f"per scene: higher on {len(per_scene['higher'])}, lower on "
                    f"{len(per_scene['lower'])}, equal on {len(per_scene['equal'])} of "
                    f"{n_scenes}; significantly higher on {len(per_scene['sig_higher'])} and "
                    f"significantly lower on {len(per_scene['sig_lower'])} of {n_scenes} scenes "
                    f"(McNemar exact, Holm-adjusted p < {alpha})")
    eq_text = ("" if eq is None else
               f"; difference {100 * eq[0]:+.1f} points, Newcombe 90% [{100 * eq[1][0]:+.1f}, "
               f"{100 * eq[1][1]:+.1f}] over {eq[4]} clusters (deff {fmt(eq[5], 2)})")
    success_measured = (f"{cand} {success_text(cand_all, 3)} vs {ref} "
                        f"{success_text(ref_all, 3)} (rate, flights, Wilson 95%); paired over "
                        f"{pairs} flights: +{plus}/-{minus} discordant pairs, McNemar exact p = "
                        f"{fmt_p(mc_p)}{eq_text}; {scene_counts}")
    margin_points = eq[3] if eq is not None and is_number(eq[3]) else tolerance
    tost_success = success_verdict_of(cand_all)
    return success_measured, margin_points, tost_success, per_scene, n_scenes, scene_counts


def cost_tost(pl, cost, alpha):
    """(margin, verdict) of the cost non-inferiority test."""
    cost_margin = pl.margins.get("cost_upper", NAN)
    if not is_number(cost.margin_p):
        tost_cost = f"{INCONCLUSIVE} (no non-inferiority test in the report)"
    elif cost.margin_p < alpha:
        tost_cost = (f"shown: the change is below +{100 * cost_margin:.0f}% (one-sided "
                     f"permutation p = {fmt_p(cost.margin_p)})")
    else:
        tost_cost = (f"{INCONCLUSIVE}: not shown below +{100 * cost_margin:.0f}% (one-sided "
                     f"permutation p = {fmt_p(cost.margin_p)})")
    return cost_margin, tost_cost


def paper_scene_misses(tolerance):
    """The paper's scenes where NEO's success is below Baseline's by more than `tolerance`."""
    paper_fail = []
    for i, s in enumerate(PAPER_SCENES):
        a, b = PAPER["Baseline"]["success"][i], PAPER["NEO"]["success"][i]
        if b < a - tolerance - 1e-9:
            paper_fail.append(f"{s} ({b:g} vs {a:g})")
    return paper_fail


def scene_bar(pl, ref, cand, alpha, tolerance, per_scene, n_scenes, scene_counts):
    """(verdict, measured text) of the project bar on per-scene success."""
    # Project bar: per-scene success within the tolerance; and whether a drop is significant.
    per_scene_fail = []
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            continue
        a, b = success_of(r)[2], success_of(c)[2]
        if is_number(a) and is_number(b) and b < a - tolerance - 1e-9:
            s_pairs = success_pairs(c)
            holm = s_pairs[4] if s_pairs else NAN
            per_scene_fail.append(f"{s} ({fmt(b, 2)} vs {fmt(a, 2)}, Holm p = {fmt_p(holm)})")
    sig_lower = per_scene["sig_lower"]
    sig_text = (f"significantly lower after Holm on {len(sig_lower)} scene(s): "
                + ", ".join(sig_lower) if sig_lower
                else f"no drop significant after Holm (McNemar exact, p < {alpha})")
    if n_scenes == 0:
        scene_verdict = f"{INCONCLUSIVE} (not measured)"
    elif sig_lower:
        scene_verdict = f"**misses the bar**: {sig_text}"
    elif per_scene_fail:
        scene_verdict = (f"{INCONCLUSIVE}: below by more than the tolerance on "
                         f"{len(per_scene_fail)} scene(s) ({', '.join(per_scene_fail)}); "
                         f"{sig_text}")
    else:
        scene_verdict = f"meets the bar (point estimates); {sig_text}"
    if per_scene["missing"]:
        scene_verdict += " (no cell for " + ", ".join(per_scene["missing"]) + ")"
    if per_scene["no_holm"]:
        scene_verdict += " (no Holm p for " + ", ".join(per_scene["no_holm"]) + ")"
    cells_n = sorted({success_of(pl.cell(s, cand))[1] for s in pl.real_scenes()
                      if pl.cell(s, cand)})
    scene_measured = (f"{n_scenes} scenes, {'/'.join(map(str, cells_n)) or '?'} flights per "
                      f"cell; worst {worst_scene(pl, ref, cand)}; {scene_counts}")
    return scene_verdict, scene_measured


def time_claim(t, t_primary, t_measured, timing):
    """(judged change, measured text, source) of the time claim."""
    # The time claim: judged on the cold regime (single shots with a flight's cache state) when
    # the timing study is given, else on the flights' own replanning time.
    time_judged, time_measured, time_source = t, t_measured, "the flights' replanning time"
    if timing is not None:
        cold, hot = timing
        time_judged, time_source = cold, "the cold timing regime"
        time_measured = (f"cold regime (single shots, caches evicted, 3 runs pooled): "
                         f"{change_text(cold)}; hot regime (warm, pinned, median of repeats, 3 "
                         f"runs pooled): {change_text(hot)}; in the flights: {t_primary}")
    return time_judged, time_measured, time_source


def rival_row(rival, cand):
    """The candidate-vs-rival row: `rival` is (label, Planning of a report against it)."""
    rival_label, rival_pl = rival
    rc = rival_pl.cell("all", cand)
    ri, rt = paired(rc, "iterations_vs_reference"), paired(rc, "replan_time_vs_reference")
    return (f"Rival: {cand} vs {rival_label} (the previous solution, no inference)", "-",
            f"iterations {change_text(ri)}; replanning time {change_text(rt)}",
            "iterations: " + rival_verdict(ri) + "; time: " + rival_verdict(rt))


def claims_note(pl, alpha, margin_points, cost_margin, protocol):
    """The paragraph under the claims table: sources, how verdicts are read, definitions."""
    return (
        f"Source: `{pl.path}`, row \"all\" (every scene pooled). Verdicts come from intervals: "
        f"\"{CONSISTENT}\" when the 95% interval contains the paper's value or lies beyond it in "
        f"the claimed direction, \"contradicts\" when it excludes the value on the wrong side, "
        f"\"{INCONCLUSIVE}\" otherwise (for a claimed reduction, also when the interval holds "
        "both the paper's value and no change). The project's own bars are met when the whole "
        "interval is on the right side of the bar, missed when it is wholly on the wrong side. "
        f"Equivalence tests (TOST at {alpha}): success within +-{100 * margin_points:.0f} "
        "points (the difference's Newcombe 90% interval on the pairs over the design effect "
        f"inside the margins), cost at most +{100 * cost_margin:.0f}% (one-sided sign-flip "
        "permutation test of the clusters); the same-success claim is judged by that "
        "equivalence, and a McNemar test that is not significant is not taken as equality. "
        "Iteration, replanning-time and cost claims use the primary change (flights both "
        "planners completed); the secondary change (all paired flights, failures included: a "
        "failed flight's means cover only the replans before it failed) is shown beside it "
        "and judged on nothing. Means and medians are over the successful flights of each "
        "planner (the paper's definition), of each flight's mean per replan; iterations are the "
        "chosen start's L-BFGS iterations, summed over the retry attempts of a replan. The "
        "paper's times are seconds on its own ROS/Python stack, so only the relative changes "
        "compare. " + definitions(pl, protocol, full=True))


def planning_section(pl, ref, cand, alpha, tolerance, cost_bar, protocol, timing=None,
                     rival=None):
    """The claims table. `timing`: (cold, hot) Paired changes of the candidate's total time per
    problem from the pooled timing regimes, the time claim judged on cold; `rival`: (label,
    Planning of a report against the rival) for the candidate-vs-rival row."""
    ref_all, cand_all = all_rows(pl, ref, cand)

    def measured(key, unit, digits):
        return measured_change(ref_all, cand_all, ref, cand, key, unit, digits)

    it, it_primary, it_measured = measured("iterations_vs_reference", "", 2)
    t, t_primary, t_measured = measured("replan_time_vs_reference", " ms", 3)
    cost, cost_primary, cost_measured = measured("cost_vs_reference", "", 2)

    (success_measured, margin_points, tost_success, per_scene, n_scenes,
     scene_counts) = success_claim(pl, ref, cand, alpha, tolerance, ref_all, cand_all)
    cost_margin, tost_cost = cost_tost(pl, cost, alpha)
    paper_fail = paper_scene_misses(tolerance)
    scene_verdict, scene_measured = scene_bar(pl, ref, cand, alpha, tolerance, per_scene,
                                              n_scenes, scene_counts)
    time_judged, time_measured, time_source = time_claim(t, t_primary, t_measured, timing)
    rows = [
        ("Paper: fewer L-BFGS iterations than Baseline", f"{pct(paper_change('iterations'), 0)}",
         it_measured, value_verdict(it, paper_change("iterations"))),
        ("Paper: less replanning time than Baseline", f"{pct(paper_change('replan_time_s'), 0)}",
         time_measured, value_verdict(time_judged, paper_change("replan_time_s"))
         + f" (judged on {time_source})"),
        ("Paper: same success rate as Baseline",
         f"same ({mean(PAPER['NEO']['success']):.2f} vs {mean(PAPER['Baseline']['success']):.2f})",
         success_measured, tost_success),
        ("Paper: trajectory cost only slightly higher", f"{pct(paper_change('cost'), 0)}",
         cost_measured, value_verdict(cost, paper_change("cost"), effect=False)),
        (f"Equivalence (TOST): success within +-{100 * margin_points:.0f} points of Baseline",
         "-", success_measured.split("; per scene")[0], tost_success),
        (f"Non-inferiority (TOST): cost at most +{100 * cost_margin:.0f}% above Baseline", "-",
         cost_primary, tost_cost),
    ]
    if rival is not None:
        rows.append(rival_row(rival, cand))
    rows += [
        ("Project: >= 35% fewer iterations", f"{pct(paper_change('iterations'), 0)}",
         it_primary, bar_verdict(it, -0.35, "-35%")),
        ("Project: lower total replanning time, inference included",
         f"{pct(paper_change('replan_time_s'), 0)}",
         time_measured if timing is not None else t_primary,
         bar_verdict(time_judged, 0.0, "0%") + f" (judged on {time_source})"),
        (f"Project: success not below Baseline by more than {tolerance * 100:.0f} points on any "
         "scene", "misses it on " + (", ".join(paper_fail) if paper_fail else "none"),
         scene_measured, scene_verdict),
    ]
    out = [f"## Claims: {cand} vs {ref}\n", "| claim | paper | measured here | verdict |",
           "|---|---|---|---|"]
    out += ["| " + " | ".join(md_cell(x) for x in r) + " |" for r in rows]
    out += ["", claims_note(pl, alpha, margin_points, cost_margin, protocol), ""]
    return "\n".join(out)
