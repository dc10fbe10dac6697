"""The planning report's other sections: per scene, all planners (with the optimizer work per
replan) and retry on vs off."""
from .formatting import fmt, fmt_p, md_cell, mean, pct, sentence
from .paired import change_text, ci_text, mcnemar_text, paired
from .paper import PAPER, PAPER_SCENES
from .planning_report import (COMPARISONS_REQUIRED, definitions, mean_median, metric, success_of,
                              success_text)


def per_scene_section(pl, ref, cand, protocol):
    out = [f"## Per scene: {cand} vs {ref}\n",
           f"| scene | success {ref} [Wilson 95%] | success {cand} [Wilson 95%] | paper success "
           f"{ref} / {cand} | success +k/-l, McNemar p (Holm p) | iterations change, primary "
           "[95% CI] p (Holm p) | replanning time change, primary | cost change, primary |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for s in pl.scenes:
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None and c is None:
            continue
        if s in PAPER_SCENES and ref in PAPER and cand in PAPER:
            i = PAPER_SCENES.index(s)
            paper = f"{PAPER[ref]['success'][i]:g} / {PAPER[cand]['success'][i]:g}"
        elif s == "all" and ref in PAPER and cand in PAPER:
            paper = f"{mean(PAPER[ref]['success']):.2f} / {mean(PAPER[cand]['success']):.2f}"
        else:
            paper = "-"
        holm = s != "all"
        changes = [change_text(paired(c, key, "completed"), holm)
                   for key in COMPARISONS_REQUIRED]
        row = [s, success_text(r), success_text(c), paper, mcnemar_text(c, holm)] + changes
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Source: `{pl.path}`. Success: rate (successes/flights) [Wilson 95% interval] over all "
        f"flights of the scene; +k/-l: paired flights only {cand} / only {ref} completed, "
        "McNemar exact p. Changes: primary only (flights both planners completed, n pairs), "
        f"{cand} against {ref}: ratio of the paired means minus one [cluster bootstrap 95% "
        "interval], sign-flip permutation p of the clusters (world seeds), Wilcoxon p as a "
        "robustness check, pairs, clusters and design effect; the secondary changes (all paired flights) are in "
        "the report's own table. Holm p adjusts each quantity's tests across the scenes (the "
        "pooled row \"all\" is a single test, without Holm). "
        + definitions(pl, protocol))
    out.append("")
    return "\n".join(out)


def planners_section(pl, protocol):
    ref = pl.reference
    out = ["## All planners, all scenes\n",
           f"| planner | flights | success [Wilson 95%] | success vs {ref}, McNemar | cost, mean "
           f"(median) | replanning time (ms), mean (median) | iterations vs {ref}, primary | "
           f"replanning time vs {ref}, primary | cost vs {ref}, primary |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for p in pl.planners:
        c = pl.cell("all", p)
        if c is None:
            continue
        n = success_of(c)[1]
        if p == ref:
            vs = ["reference"] * 4
        else:
            vs = [mcnemar_text(c)] + [change_text(paired(c, key, "completed"))
                                      for key in COMPARISONS_REQUIRED]
        row = [p, str(n), success_text(c), vs[0], mean_median(c, "trajectory_cost", 1),
               mean_median(c, "replan_time_ms", 3)] + vs[1:]
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Source: `{pl.path}`, row \"all\". Cost and replanning time: mean (median) over "
        "successful flights of each flight's mean per replan. Changes against "
        f"{ref}: primary (flights both completed), [cluster bootstrap 95% CI], permutation p, "
        "Wilcoxon p (robustness), n pairs, clusters, design effect. "
        + definitions(pl, protocol))
    out.append("")
    out.append("### Optimizer work per replan\n")
    out.append("| planner | iterations, chosen start | iterations, all starts | cost evaluations | "
               "solves (retry attempts) | optimizer us / iteration | optimizer us / evaluation |")
    out.append("|---|---:|---:|---:|---:|---:|---:|")
    for p in pl.planners:
        c = pl.cell("all", p)
        if c is None:
            continue
        row = [p] + [mean_median(c, key, 2) for key in (
            "iterations", "total_iterations", "evaluations", "attempts", "opt_us_per_iteration",
            "opt_us_per_evaluation")]
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        "Per replan, mean (median) over successful flights of each flight's mean: \"chosen "
        "start\" counts the L-BFGS iterations of the start a planner keeps, \"all starts\" every "
        "start of a multi-start planner (the Expert; the two are equal for single-start "
        "planners), both summed over the retry attempts; cost evaluations likewise over every "
        "start and attempt; solves = optimizations per replan (1 + the retry protocol's "
        "re-solves; a multi-start planner's first solve, over all its starts, counts as one; 0 "
        "for a planner that does not optimize). Optimizer us per iteration / "
        "per evaluation: a flight's optimizer time over its iterations (all starts) / "
        "evaluations. \"-\": not in the report. Nothing in this table is paired. "
        + definitions(pl, protocol, pairing=False))
    out.append("")
    return "\n".join(out)


def protocol_section(pl, nr, ref, cand, protocol):
    """Retry on (pl) vs retry off (nr): success, iterations and the primary iteration change."""
    out = ["## Protocol: retry on vs off\n"]
    planners = [p for p in pl.planners if p in nr.planners]
    notes = []
    if nr.reference != pl.reference:
        notes.append(f"the retry-off report compares against {nr.reference!r}, the retry-on "
                     f"report against {pl.reference!r}")
    if sorted(nr.real_scenes()) != sorted(pl.real_scenes()):
        notes.append("the scenes differ: retry on " + ", ".join(pl.real_scenes())
                     + "; retry off " + ", ".join(nr.real_scenes()))
    if nr.metric_description != pl.metric_description:
        notes.append(f"the cost metrics differ (retry off: {nr.metric_description})")
    if not planners:
        out.append(f"`{nr.path}` shares no planner with `{pl.path}` (planners: "
                   f"{', '.join(map(str, nr.planners))}).\n")
        return "\n".join(out)
    vs_ref = pl.reference
    out.append(f"| planner | success, retry on | success, retry off | iterations, retry on | "
               f"iterations, retry off | solves per replan, on / off | iterations vs {vs_ref}, "
               f"primary, retry on | iterations vs {vs_ref}, primary, retry off | success vs "
               f"{vs_ref}, McNemar, on / off |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for p in planners:
        on, off = pl.cell("all", p), nr.cell("all", p)
        if p == pl.reference:
            changes = ["reference", "reference", "reference"]
        else:
            changes = [change_text(paired(on, "iterations_vs_reference", "completed")),
                       change_text(paired(off, "iterations_vs_reference", "completed")),
                       f"{mcnemar_text(on)} / {mcnemar_text(off)}"]
        row = [p, success_text(on), success_text(off), mean_median(on, "iterations"),
               mean_median(off, "iterations"),
               f"{fmt(metric(on, 'attempts'), 2)} / {fmt(metric(off, 'attempts'), 2)}"] + changes
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    summary = ""
    if cand in planners and ref in planners:
        a = paired(pl.cell("all", cand), "iterations_vs_reference", "completed")
        b = paired(nr.cell("all", cand), "iterations_vs_reference", "completed")
        summary = (f"{cand}'s primary iteration change against {ref}: {pct(a.rc)} {ci_text(a)} "
                   f"(p = {fmt_p(a.p)}) with retries, {pct(b.rc)} {ci_text(b)} "
                   f"(p = {fmt_p(b.p)}) without. ")
    out.append(
        f"Sources: retry on `{pl.path}` ({protocol}); retry off `{nr.path}` (flight.retry = off: "
        "one solve per replan from the planner's own initial guess(es), no re-solve), the same "
        "scenes and seeds. Row \"all\" (every scene pooled). " + summary
        + "Success: rate (successes/flights) [Wilson 95%]. Iterations: the chosen start's "
        "L-BFGS iterations per replan (summed over attempts under retry), mean (median) over "
        "successful flights; solves per replan: mean over successful flights. Within each "
        f"protocol the change against {vs_ref} is primary (flights both planners completed, "
        "[cluster bootstrap 95% CI], permutation p, Wilcoxon p, n pairs, clusters) and McNemar "
        "compares paired outcomes (+k/-l); across "
        "the protocols nothing is paired or tested. " + sentence(pl.metric_description)
        + (" Note: " + "; ".join(notes) + "." if notes else ""))
    out.append("")
    return "\n".join(out)
