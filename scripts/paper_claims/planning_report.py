"""The planning report (`warmstart report DIR --table planning --format json`): its cells,
validated for every key the summary needs, the metrics and success rates of a cell, and the
definitions paragraph under a planning table."""
import sys

from .formatting import NAN, fmt, is_number, num, sentence


METRICS_REQUIRED = ["trajectory_cost", "replan_time_ms", "iterations"]
COMPARISONS_REQUIRED = ["iterations_vs_reference", "replan_time_vs_reference", "cost_vs_reference"]


class Planning:
    def __init__(self, table, path):
        self.path = path
        cells = table.get("cells")
        if not isinstance(cells, list) or not cells:
            sys.exit(f"{path}: no planning cells (key \"cells\"; is it "
                     "`warmstart report DIR --table planning --format json`?)")
        self.cells = [c for c in cells if isinstance(c, dict)]
        self.reference = table.get("reference")
        if not isinstance(self.reference, str) or not self.reference:
            self.missing("the top level", "reference")
        self.scenes = list(table.get("scenes") or [])
        self.planners = list(table.get("planners") or [])
        for c in self.cells:
            for key in ("scene", "planner"):
                if not isinstance(c.get(key), str):
                    self.missing("a cell", key)
            if c["scene"] not in self.scenes:
                self.scenes.append(c["scene"])
            if c["planner"] not in self.planners:
                self.planners.append(c["planner"])
        self.validate()
        self.margins = table.get("margins") if isinstance(table.get("margins"), dict) else {}
        self.metric = table.get("metric")
        self.metric_description = table.get("metric_description")
        if not isinstance(self.metric_description, str) or not self.metric_description:
            print(f"warning: {path}: no \"metric_description\"; the trajectory-cost metric is "
                  "named by \"metric\" only", file=sys.stderr)
            self.metric_description = (f"trajectory cost: metric {self.metric!r}"
                                       if self.metric else "trajectory cost: metric not stated "
                                       "in the report")

    def missing(self, where, key):
        sys.exit(f"{self.path}: {where} has no key \"{key}\" (written by `warmstart report DIR "
                 "--table planning --format json` of this version; an older report? regenerate "
                 "it)")

    def validate(self):
        """Exit naming the file and the key when a key the summary needs is missing."""
        for c in self.cells:
            where = f"cell (scene {c['scene']!r}, planner {c['planner']!r})"
            for key in ("flights", "successes"):
                if not is_number(c.get(key)):
                    self.missing(where, key)
            for key in METRICS_REQUIRED:
                if not isinstance(c.get(key), dict):
                    self.missing(where, key)
                if "mean_successful" not in c[key]:
                    self.missing(where, f"{key}.mean_successful")
            if c["planner"] == self.reference or self.cell(c["scene"], self.reference) is None:
                continue
            s = c.get("success_vs_reference")
            if not isinstance(s, dict):
                self.missing(where, "success_vs_reference")
            for field in ("pairs", "only_planner", "only_reference", "mcnemar_p",
                          "mcnemar_p_holm", "difference", "newcombe90", "equivalent",
                          "design_effect", "clusters"):
                if field not in s:
                    self.missing(where, f"success_vs_reference.{field}")
            for key in COMPARISONS_REQUIRED:
                v = c.get(key)
                if not isinstance(v, dict):
                    self.missing(where, key)
                for which in ("completed", "all"):
                    if not isinstance(v.get(which), dict):
                        self.missing(where, f"{key}.{which}")
                    for field in ("pairs", "clusters", "relative_change", "bootstrap95",
                                  "permutation_p", "permutation_p_holm", "wilcoxon_p",
                                  "wilcoxon_p_holm", "design_effect"):
                        if field not in v[which]:
                            self.missing(where, f"{key}.{which}.{field}")

    def cell(self, scene, planner):
        for c in self.cells:
            if c.get("scene") == scene and c.get("planner") == planner:
                return c
        return None

    def real_scenes(self):
        return [s for s in self.scenes if s != "all"]


def metric(cell, key, field="mean_successful"):
    if not cell:
        return NAN
    v = cell.get(key)
    if isinstance(v, dict):
        v = v.get(field)
    return v if is_number(v) else NAN


def mean_median(cell, key, digits=2, scope="successful"):
    """'20.95 (med 20.47)': mean and median over successful (or all) flights; '-' if absent."""
    m = metric(cell, key, f"mean_{scope}")
    if not is_number(m):
        return "-"
    med = metric(cell, key, f"median_{scope}")
    return fmt(m, digits) + (f" (med {fmt(med, digits)})" if is_number(med) else "")


def success_of(cell):
    """(successes, flights, rate) of a planning cell."""
    if not cell:
        return 0, 0, NAN
    n = int(num(cell.get("flights")) if is_number(cell.get("flights")) else 0)
    k = int(num(cell.get("successes")) if is_number(cell.get("successes")) else 0)
    rate = cell.get("success_rate")
    if not is_number(rate):
        rate = k / n if n else NAN
    return k, n, rate


def success_text(cell, digits=2):
    """'0.90 (18/20) [0.70, 0.97]': rate, count, Wilson 95% interval."""
    if not cell:
        return "-"
    k, n, rate = success_of(cell)
    w = cell.get("success_wilson95")
    lo, hi = (num(w[0]), num(w[1])) if isinstance(w, list) and len(w) == 2 else (NAN, NAN)
    return f"{fmt(rate, digits)} ({k}/{n}) [{fmt(lo, 2)}, {fmt(hi, 2)}]"


def definitions(pl, protocol, full=False, pairing=True):
    """The definitions under a planning table: pairing, protocol, cost metric; with full, the
    statistics too (once, under the claims)."""
    text = ("Paired flights share scene, world seed and run seed; primary changes pair the "
            "flights both planners completed (both successful), secondary changes all paired "
            "flights, failures included. " if pairing else "")
    if full:
        text += ("A change is the ratio of the paired means minus one, with a cluster "
                 "bootstrap 95% interval and a paired sign-flip permutation p of the same ratio "
                 "(testing no change): the flights of one scene and world seed, all its run "
                 "seeds, are one cluster, resampled and permuted together; n pairs, clusters and "
                 "the design effect (deff, the variance with clusters as units over the same "
                 "with pairs as units) are given, and the Wilcoxon signed-rank p over the pairs "
                 "is a robustness check that ignores the clusters. Success is compared by "
                 "McNemar's exact test on the paired outcomes (+k/-l: pairs only the planner / "
                 "only the reference completed); Holm p adjusts one planner's tests of one "
                 "quantity across the scenes (the pooled row \"all\" is a single test, without "
                 "Holm). Replanning time: the planner's whole wall time per replan "
                 "(initializer, network inference included, plus optimizer), on the machine of "
                 "the run (see Timing). ")
    return text + f"Protocol: {protocol}. " + sentence(pl.metric_description)
