"""Three-valued verdicts from intervals (consistent / contradicts / inconclusive), the
project's bars, success equivalence (TOST) and the per-scene success comparison."""
from .formatting import NAN, is_number, num, pct
from .paired import ci_text, success_pairs
from .planning_report import success_of


# Three-valued verdicts, from intervals (issue 30): a claim is "consistent with the paper" when
# the 95% interval contains the paper's value or lies beyond it in the claimed direction, it
# "contradicts" the paper when the interval excludes the value on the wrong side, and it is
# "inconclusive" otherwise (no interval; or, for a claimed effect, an interval that holds both
# the paper's value and no change at all).
CONSISTENT = "consistent with the paper"
CONTRADICTS = "**contradicts the paper**"
INCONCLUSIVE = "inconclusive"


def has_interval(c):
    return c.pairs > 0 and is_number(c.lo) and is_number(c.hi)


def value_verdict(c, paper_value, effect=True):
    """The interval of a change claimed to be at most `paper_value` (a reduction, or a cost
    'only slightly higher') against the paper's value. `effect`: the claim is that there is a
    change (the paper's value is not 'no change'), so an interval that contains both the paper's
    value and 0 cannot tell them apart."""
    if not has_interval(c):
        return f"{INCONCLUSIVE} (no interval)"
    ci = ci_text(c)
    if c.lo > paper_value:
        return f"{CONTRADICTS}: the 95% interval {ci} lies above the paper's {pct(paper_value, 0)}"
    if c.hi < paper_value:
        return f"{CONSISTENT}: the 95% interval {ci} lies beyond the paper's {pct(paper_value, 0)}"
    if effect and c.lo <= 0 <= c.hi:
        return (f"{INCONCLUSIVE}: the 95% interval {ci} holds both the paper's "
                f"{pct(paper_value, 0)} and no change")
    return f"{CONSISTENT}: the 95% interval {ci} contains the paper's {pct(paper_value, 0)}"


def bar_verdict(c, bar, bar_text):
    """A project bar: the change must be below `bar` (e.g. -0.35 for 35% fewer). Met when the
    whole 95% interval is below it, missed when the whole interval is above it."""
    if not has_interval(c):
        return f"{INCONCLUSIVE} (no interval)"
    if c.hi < bar:
        return f"meets the bar: the 95% interval {ci_text(c)} lies below {bar_text}"
    if c.lo > bar:
        return f"**misses the bar**: the 95% interval {ci_text(c)} lies above {bar_text}"
    return f"{INCONCLUSIVE}: the 95% interval {ci_text(c)} straddles {bar_text}"


def success_equivalence(cell):
    """(difference, (lo, hi) Newcombe 90%, equivalent, margin, clusters, design effect) of a
    planning cell's success_vs_reference, or None."""
    v = (cell or {}).get("success_vs_reference")
    if not isinstance(v, dict):
        return None
    ci = v.get("newcombe90")
    lo, hi = (num(ci[0]), num(ci[1])) if isinstance(ci, list) and len(ci) == 2 else (NAN, NAN)
    return (num(v.get("difference")), (lo, hi), bool(v.get("equivalent")),
            num(v.get("margin_points")), v.get("clusters"), num(v.get("design_effect")))


def success_verdict_of(cell):
    """'Same success' by TOST: equivalent within the margin (Newcombe's 90% interval inside it)
    is consistent; an interval wholly outside the margin contradicts; else inconclusive."""
    e = success_equivalence(cell)
    if e is None or not is_number(e[1][0]):
        return f"{INCONCLUSIVE} (no interval)"
    d, (lo, hi), equivalent, margin, _, _ = e
    band = f"+-{100 * margin:.0f} points"
    ci = f"[{100 * lo:+.1f}, {100 * hi:+.1f}] points"
    if equivalent:
        return f"{CONSISTENT}: equivalent within {band} (90% interval {ci}, TOST at 5%)"
    if lo >= margin or hi <= -margin:
        return f"{CONTRADICTS}: the 90% interval {ci} lies outside {band}"
    return (f"{INCONCLUSIVE}: the 90% interval {ci} reaches beyond {band}, so equivalence is not "
            "shown (and no difference is shown either)")


def rival_verdict(c):
    """A comparison with a rival that makes no claim of its own: which way the interval lies."""
    if not has_interval(c):
        return f"{INCONCLUSIVE} (no interval)"
    if c.hi < 0:
        return f"lower ({pct(c.rc)} {ci_text(c)})"
    if c.lo > 0:
        return f"**higher** ({pct(c.rc)} {ci_text(c)})"
    return f"{INCONCLUSIVE} ({pct(c.rc)} {ci_text(c)})"


def scene_success(pl, ref, cand, alpha):
    """Per-scene success comparison: lists of scenes higher / lower / equal, and those of them
    significantly so (McNemar exact, Holm-adjusted p < alpha)."""
    out = {"higher": [], "lower": [], "equal": [], "sig_higher": [], "sig_lower": [],
           "missing": [], "no_holm": []}
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            out["missing"].append(s)
            continue
        a, b = success_of(r)[2], success_of(c)[2]
        sp = success_pairs(c)
        p_holm = sp[4] if sp else NAN
        if not is_number(p_holm):
            out["no_holm"].append(s)
        if not (is_number(a) and is_number(b)):
            out["missing"].append(s)
        elif b > a + 1e-12:
            out["higher"].append(s)
            if is_number(p_holm) and p_holm < alpha:
                out["sig_higher"].append(s)
        elif b < a - 1e-12:
            out["lower"].append(s)
            if is_number(p_holm) and p_holm < alpha:
                out["sig_lower"].append(s)
        else:
            out["equal"].append(s)
    return out


def worst_scene(pl, ref, cand):
    worst, worst_diff = None, None
    for s in pl.real_scenes():
        r, c = pl.cell(s, ref), pl.cell(s, cand)
        if r is None or c is None:
            continue
        d = success_of(c)[2] - success_of(r)[2]
        if is_number(d) and (worst_diff is None or d < worst_diff):
            worst, worst_diff = s, d
    if worst is None:
        return "n/a"
    return f"{worst} ({100 * worst_diff:+.0f} points)"
