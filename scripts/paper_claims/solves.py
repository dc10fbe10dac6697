"""Solves (`warmstart report DIR --table solves --format json`, reports/solves_table.cc): the
same replanning problems solved by each planner."""
from .formatting import NAN, fmt, is_number, md_cell, num
from .paired import change_text, paired


def work_table(rows, table, show_scene, cost_reference):
    """The table of iterations, evaluations, solves, times and cost per planner."""
    out = []

    def get(c, key):
        return num(c.get(key))

    def count(c, key):
        v = c.get(key)
        return f"{v:.0f}" if is_number(v) else "-"

    lead = "| scene " if show_scene else ""
    lead_rule = "|---" if show_scene else ""
    out.append(lead + "| planner | problems | accepted | iterations, mean (median) | "
               "iterations, all starts | evaluations | evaluations / iteration | solves | "
               "total (ms) | initializer (ms) | optimizer (ms) | optimizer us / iteration | "
               f"optimizer us / evaluation | cost | cost vs {cost_reference} |")
    out.append(lead_rule + "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
               "---:|---:|")
    for c in rows:
        it_mean, it_med = get(c, "iterations_mean"), get(c, "iterations_median")
        evals, total_it = get(c, "evaluations_mean"), get(c, "total_iterations_mean")
        per_it = evals / total_it if is_number(evals) and is_number(total_it) and total_it else NAN
        problems, accepted = c.get("problems"), c.get("accepted")
        accepted_text = (f"{accepted:.0f}/{problems:.0f}" if is_number(accepted)
                         and is_number(problems) else count(c, "accepted"))
        iterations = fmt(it_mean, 2) + (f" ({fmt(it_med, 1)})" if is_number(it_med) else "")
        cost_vs = ("reference" if c.get("planner") == table.get("cost_reference")
                   else change_text(paired(c, "cost_vs_cost_reference")))
        row = ([c.get("scene")] if show_scene else []) + [
            c["planner"], count(c, "problems"), accepted_text, iterations, fmt(total_it, 2),
            fmt(evals, 2), fmt(per_it, 2), fmt(get(c, "attempts_mean"), 2),
            fmt(get(c, "total_ms_mean")), fmt(get(c, "init_ms_mean")), fmt(get(c, "opt_ms_mean")),
            fmt(get(c, "opt_us_per_iteration"), 2), fmt(get(c, "opt_us_per_evaluation"), 2),
            fmt(get(c, "cost_mean"), 2), cost_vs]
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    return out


def first_search_lines(rows):
    """Where the optimizer starts: the gradient norm at the guess and the first line search."""
    out = []
    first_search = []
    for c in rows:
        g, t = num(c.get("initial_gradient_norm_median")), num(
            c.get("first_line_search_evaluations_mean"))
        if is_number(g) or is_number(t):
            first_search.append(f"{c['planner']} {fmt(g, 3)} / {fmt(t, 2)}")
    if first_search:
        out.append("")
        out.append("Where the optimizer starts, per planner: median gradient norm at the guess / "
                   "mean trial points (cost evaluations) of the first line search, of the kept "
                   "solve (`initial_gradient_norm_median`, `first_line_search_evaluations_mean` "
                   "in the JSON): " + "; ".join(first_search) + ".")
    return out


def changes_table(rows, table, show_scene, reference):
    """The paired changes of iterations, total time and optimizer time against the reference."""
    lead = "| scene " if show_scene else ""
    lead_rule = "|---" if show_scene else ""
    out = []
    out.append(lead + f"| planner | iterations vs {reference}, primary | secondary | total time "
               f"vs {reference}, primary | secondary | optimizer time vs {reference}, primary | "
               "secondary |")
    out.append(lead_rule + "|---|---:|---:|---:|---:|---:|---:|")
    for c in rows:
        if c.get("planner") == table.get("reference"):
            changes = ["reference"] * 6
        else:
            changes = []
            for key in ("iterations_vs_reference", "time_vs_reference", "opt_time_vs_reference"):
                changes += [change_text(paired(c, key)), change_text(paired(c, key + "_all"))]
        row = ([c.get("scene")] if show_scene else []) + [c["planner"]] + changes
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    return out


def solves_section(path, table, protocol):
    out = ["## Solves: the same replanning problems solved by each planner\n"]
    cells = [c for c in (table.get("cells") or []) if isinstance(c, dict)]
    cells = [c for c in cells if isinstance(c.get("planner"), str)]
    if not cells:
        keys = ", ".join(sorted(table.keys()))
        out.append(f"`{path}`: no cells naming a planner (top-level keys: {keys}).\n")
        return "\n".join(out)
    reference = table.get("reference") or "the reference"
    cost_reference = table.get("cost_reference") or "the cost reference"
    scenes = []
    for c in cells:
        if c.get("scene") not in scenes:
            scenes.append(c.get("scene"))
    # The pooled "all" row where the report has one (it writes one for more than one scene).
    if "all" in scenes:
        rows, show_scene = [c for c in cells if c.get("scene") == "all"], False
    else:
        rows, show_scene = cells, len(scenes) > 1
    out += work_table(rows, table, show_scene, cost_reference)
    out.append("")
    out.append(
        f"Source: `{path}`" + (", the pooled row \"all\" of each planner" if "all" in scenes
                              else "") + ". Per replanning problem, means over all problems "
        "(iterations also the median): iterations are the chosen start's L-BFGS iterations "
        "summed over retry attempts, \"all starts\" every start and attempt; evaluations: cost "
        "evaluations over every start and attempt; evaluations / iteration = mean evaluations "
        "/ mean iterations (all starts); solves: optimizations per problem (retry attempts). "
        "Times are wall-clock (total = initializer + optimizer); optimizer us per iteration / "
        "per evaluation: all optimizer time over all iterations (all starts) / evaluations. "
        "Cost: the optimizer's final cost (a planner that does not optimize: its guess's cost), "
        f"compared with {cost_reference} paired over all problems both solved (accepted or "
        f"not; [95% CI], permutation p, Wilcoxon p, n pairs, clusters). Protocol: {protocol} "
        "(the summary's --protocol; "
        "the solves report does not record it). \"-\": not in the report, or no pairs.")
    out += first_search_lines(rows)
    out.append("")
    out += changes_table(rows, table, show_scene, reference)
    out.append("")
    out.append(
        f"Changes against {reference} are paired over the same replanning problems (solved "
        "from the same observation): the ratio of the paired means minus one, with the problems "
        "of one source flight as one cluster: cluster bootstrap 95% interval, sign-flip "
        "permutation p of the clusters, Wilcoxon signed-rank p over the problems as a "
        "robustness check, n pairs, clusters, design effect. Primary: the problems both planners "
        "solved acceptably; secondary: all problems. No multiple-test adjustment. Protocol: "
        f"{protocol}.\n")
    return "\n".join(out)


def solves_cell(table, planner):
    """The pooled ("all") or only scene's cell of a planner in a solves report, or None."""
    cells = [c for c in table.get("cells", []) if isinstance(c, dict)
             and c.get("planner") == planner]
    pooled = [c for c in cells if c.get("scene") == "all"]
    return (pooled or cells or [None])[0]
