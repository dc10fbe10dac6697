"""Replanning time: the break-even initializer budget of the time claim."""
from .formatting import NAN, fmt, is_number, md_cell, num, share
from .paired import change_text, paired
from .sizes import sizes_subsection
from .solves import solves_cell


def break_even(ref, cand):
    """Per replanning problem, from means over all problems: what the candidate's initializer
    may cost for its total time to equal the reference's, and the iteration reduction it would
    need at its measured initializer cost. Returns a dict of floats (NaN where undefined)."""
    ref_total, ref_iters = num(ref.get("total_ms_mean")), num(ref.get("total_iterations_mean"))
    ref_us_it = num(ref.get("opt_us_per_iteration"))
    init, opt = num(cand.get("init_ms_mean")), num(cand.get("opt_ms_mean"))
    cand_us_it = num(cand.get("opt_us_per_iteration"))
    cand_iters = num(cand.get("total_iterations_mean"))
    out = {"ref_total_ms": ref_total, "init_ms": init, "opt_ms": opt,
           "budget_ms": ref_total - opt, "ref_us_per_iteration": ref_us_it,
           "cand_us_per_iteration": cand_us_it,
           "measured_reduction": 1 - cand_iters / ref_iters if ref_iters else NAN}

    def needed(us_per_iteration):
        if not (is_number(us_per_iteration) and us_per_iteration > 0 and ref_iters):
            return NAN
        return 1 - (ref_total - init) * 1e3 / (us_per_iteration * ref_iters)
    out["needed_reduction"] = needed(cand_us_it)
    out["needed_reduction_at_ref_cost"] = needed(ref_us_it)
    return out


def break_even_rows(reference, candidate, total, opt, b, be_text):
    """(quantity, value) rows of the break-even table."""
    return [
        (f"total time vs {reference}, inference included (primary)", change_text(total)),
        (f"optimizer time alone vs {reference} (primary)", change_text(opt)),
        (f"{reference} total time per problem (ms, mean)", fmt(b["ref_total_ms"], 4)),
        (f"{candidate} initializer time per problem (ms, mean)", fmt(b["init_ms"], 4)),
        (f"{candidate} optimizer time per problem (ms, mean)", fmt(b["opt_ms"], 4)),
        ("break-even initializer budget (ms): reference total - candidate optimizer",
         fmt(b["budget_ms"], 4)),
        ("the same, per problem paired, mean [cluster bootstrap 95%] (us)", be_text),
        ("iterations saved, measured (all problems)", share(b["measured_reduction"])),
        (f"iterations saved needed at today's initializer time, at {candidate}'s cost per "
         "iteration", share(b["needed_reduction"])),
        ("the same, if its iterations cost what the reference's do", share(
            b["needed_reduction_at_ref_cost"])),
        (f"optimizer us / iteration, {reference} / {candidate}",
         f"{fmt(b['ref_us_per_iteration'], 2)} / {fmt(b['cand_us_per_iteration'], 2)}"),
    ]


def break_even_section(solves_path, table, reference, candidate, sizes=None):
    """The time claim settled on the timing study: whether the candidate's total replanning time
    (inference included) is below the reference's, and else the measured break-even. `sizes`:
    (path, table, config path, figure path, figure link) of the network-size study on
    validation worlds."""
    out = ["## Replanning time: the break-even\n"]
    ref, cand = solves_cell(table, reference), solves_cell(table, candidate)
    if ref is None or cand is None:
        out.append(f"`{solves_path}` lacks {reference!r} or {candidate!r}: not measured.\n")
        return "\n".join(out)
    total = paired(cand, "time_vs_reference")
    opt = paired(cand, "opt_time_vs_reference")
    b = break_even(ref, cand)
    be = cand.get("break_even_bootstrap95")
    be_text = (f"{fmt(1e3 * num(cand.get('break_even_ms')), 1)} [{fmt(1e3 * num(be[0]), 1)}, "
               f"{fmt(1e3 * num(be[1]), 1)}]" if isinstance(be, list) and len(be) == 2 else "-")
    wins = is_number(total.rc) and total.rc < 0 and is_number(total.p) and total.p < 0.05
    verdict = (f"**{candidate} is faster**" if wins else f"**{candidate} is not faster**")
    out.append("| quantity | value |")
    out.append("|---|---:|")
    rows = break_even_rows(reference, candidate, total, opt, b, be_text)
    for name, value in rows:
        out.append(f"| {md_cell(name)} | {md_cell(value)} |")
    out.append("")
    budget = b["budget_ms"]
    out.append(
        f"{verdict} than {reference} on the timing study ({change_text(total)}). " + (
            "" if wins else
            f"It would break even with an initializer of {fmt(budget * 1e3, 1)} us per problem "
            f"(the paired budget's mean and 95% interval: {be_text} us; "
            f"today {fmt(b['init_ms'] * 1e3, 1)} us), or, at today's initializer time, with "
            f"{share(b['needed_reduction'])} fewer iterations than {reference} (measured: "
            f"{share(b['measured_reduction'])})."))
    out.append("")
    out.append(
        f"Source: `{solves_path}`, the timing study (each problem solved after a warm-up, the "
        "median of its timed repeats, one pinned CPU, `--jobs 1`: the hot regime, one run; the "
        "cold regime and the pooled runs are the section above). Changes: paired over the "
        "problems both planners solved acceptably, [95% CI], permutation p, Wilcoxon p, n "
        "pairs, clusters. Break-even "
        "quantities use means over all problems: budget = reference total time - candidate "
        "optimizer time; the iteration reduction needed = 1 - (reference total - candidate "
        "initializer) / (cost per iteration x reference iterations, all starts).\n")
    if sizes:
        out.append(sizes_subsection(*sizes))
    return "\n".join(out)
