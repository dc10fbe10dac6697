"""Paired comparisons of a report (relative change, cluster bootstrap interval, permutation,
Wilcoxon and McNemar p) and their table-cell text."""
import collections

from .formatting import NAN, fmt, fmt_p, is_number, num, pct


# One paired comparison: relative change of the paired means, its cluster bootstrap 95%
# interval, the sign-flip permutation p of the clusters (the primary test) and its Holm
# adjustment across scenes (NaN where there is none), the number of pairs, the Wilcoxon p and its
# Holm adjustment (a robustness check that ignores the clusters), the number of clusters, the
# design effect and (cost comparisons) the non-inferiority test's p at the report's margin.
Paired = collections.namedtuple("Paired", "rc lo hi p p_holm pairs w w_holm clusters deff margin_p")
NO_PAIRS = Paired(NAN, NAN, NAN, NAN, NAN, 0, NAN, NAN, 0, NAN, NAN)


def paired_of(v):
    """Paired from one {"pairs", "clusters", "relative_change", "bootstrap95", "permutation_p",
    "wilcoxon_p", "design_effect"[, ..._holm][, "margin_test"]} (reports/number_format.h)."""
    if not isinstance(v, dict):
        return NO_PAIRS
    ci = v.get("bootstrap95")
    lo, hi = (ci[0], ci[1]) if isinstance(ci, list) and len(ci) == 2 else (NAN, NAN)
    pairs, clusters = v.get("pairs"), v.get("clusters")
    margin = v.get("margin_test") if isinstance(v.get("margin_test"), dict) else {}
    return Paired(num(v.get("relative_change")), num(lo), num(hi), num(v.get("permutation_p")),
                  num(v.get("permutation_p_holm")), int(pairs) if is_number(pairs) else 0,
                  num(v.get("wilcoxon_p")), num(v.get("wilcoxon_p_holm")),
                  int(clusters) if is_number(clusters) else 0, num(v.get("design_effect")),
                  num(margin.get("p")))


def paired(cell, key, which="completed"):
    """The comparison `key` of a cell: for the planning report's {"completed": P, "all": P},
    `which` picks PRIMARY ("completed": flights both planners completed) or SECONDARY ("all":
    all paired flights); a flat P (the solves report's) is returned as it is."""
    v = (cell or {}).get(key)
    if isinstance(v, dict) and ("completed" in v or "all" in v):
        v = v.get(which)
    return paired_of(v)


def ci_text(c):
    return f"[{pct(c.lo)}, {pct(c.hi)}]"


def clusters_text(c):
    return f"{c.clusters} clusters, deff {fmt(c.deff, 2)}"


def change_text(c, holm=False):
    """'-27.4% [-33.4%, -21.0%] p=5.0e-05, Holm p=...; Wilcoxon p=... (n=171, 90 clusters, deff
    1.21)' for a table cell: permutation p first, the Wilcoxon robustness check after."""
    if c.pairs == 0:
        return "- (n=0)"
    if c.clusters == 0 and not is_number(c.p):
        # A report from before the clustered statistics: paired bootstrap over the rows.
        return f"{pct(c.rc)} {ci_text(c)} Wilcoxon p={fmt_p(c.w)} (n={c.pairs}; older report, unclustered)"
    text = f"{pct(c.rc)} {ci_text(c)} p={fmt_p(c.p)}"
    if holm:
        text += f", Holm p={fmt_p(c.p_holm)}"
    return text + f"; Wilcoxon p={fmt_p(c.w)} (n={c.pairs}, {clusters_text(c)})"


def success_pairs(cell):
    """(pairs, only_planner, only_reference, mcnemar_p, mcnemar_p_holm) or None."""
    v = (cell or {}).get("success_vs_reference")
    if not isinstance(v, dict):
        return None
    def count(key):
        x = v.get(key)
        return int(x) if is_number(x) else 0
    return (count("pairs"), count("only_planner"), count("only_reference"),
            num(v.get("mcnemar_p")), num(v.get("mcnemar_p_holm")))


def mcnemar_text(cell, holm=False):
    s = success_pairs(cell)
    if s is None:
        return "-"
    pairs, plus, minus, p, p_holm = s
    text = f"+{plus}/-{minus} p={fmt_p(p)}"
    if holm:
        text += f", Holm p={fmt_p(p_holm)}"
    return text + f" (n={pairs})"
