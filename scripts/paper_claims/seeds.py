"""The held-out spread over training seeds, and the seeds' validation ranking."""
import json

from .formatting import fmt, is_number, mean, num, pct
from .loading import load_table
from .paired import change_text, paired


def seeds_section(path, table, card_path, validation_path="models/seeds/validation.json"):
    """The held-out spread over the training seeds' models (benchmarks/configs/
    neural-seeds-test.json): each NEO-seedK planner's primary iteration change against the
    reference on the test problems, their mean and range, and which one is shipped."""
    cells = [c for c in table.get("cells", []) if isinstance(c, dict)]
    rows = {}
    for c in cells:
        label = str(c.get("planner", ""))
        if label.startswith("NEO-seed") and c.get("scene") in ("all", "poles"):
            rows.setdefault(label, c)
    out = ["## Held-out spread over training seeds\n"]
    if not rows:
        out.append(f"`{path}` has no NEO-seedK planners: not measured.\n")
        return "\n".join(out)
    shipped = None
    try:
        with open(card_path) as f:
            shipped = json.load(f).get("train_config", {}).get("seed")
    except (OSError, ValueError):
        pass
    out.append("| model | training seed | iterations vs reference (primary) | total time vs "
               "reference (primary) | iterations (mean) | accepted | shipped |")
    out.append("|---|---:|---:|---:|---:|---:|---|")
    changes = []
    for label in sorted(rows):
        c = rows[label]
        seed = label[len("NEO-seed"):]
        it = paired(c, "iterations_vs_reference")
        tm = paired(c, "time_vs_reference")
        changes.append(it.rc)
        problems = c.get("problems") or 0
        accepted = c.get("accepted")
        share = f"{accepted}/{problems}" if is_number(accepted) else "-"
        mark = "yes" if shipped is not None and str(shipped) == seed else ""
        out.append(f"| {label} | {seed} | {change_text(it)} | {change_text(tm)} | "
                   f"{fmt(num(c.get('iterations_mean')), 2)} | {share} | {mark} |")
    finite = [x for x in changes if is_number(x)]
    if finite:
        out.insert(1, f"**Headline: the mean over the {len(finite)} training seeds, "
                      f"{pct(mean(finite))} iterations against the reference (range "
                      f"{pct(min(finite))} to {pct(max(finite))})**, not the shipped model's "
                      "own number, because the shipped model was not chosen blind (below).\n")
    validation = validation_ranking(validation_path)
    out.append("")
    out.append(f"Source: `{path}`. The same held-out test problems (poles world seeds 1-20 and "
               "201-220, at most 5 replanning problems of each expert flight) solved by the "
               "model of each training seed; changes are paired against the reference over the "
               "problems both solved acceptably (primary), with cluster (source flight) "
               "bootstrap 95% intervals, permutation p and Wilcoxon p. How the shipped model was "
               "chosen, told truthfully: the rule is the median iteration change on the "
               "validation worlds (181-188, `models/seeds/validation.md`), but the re-selection "
               "under world generator 2 was made after test results for all three seeds had "
               "been committed, so it was not blind to these test problems. "
               + (f"On validation the seeds rank {validation}; a median-of-three rule decided by "
                  "a gap that small picks noise, which is why the headline is the mean over the "
                  "seeds." if validation else "") + "\n")
    return "\n".join(out)


def validation_ranking(path):
    """'seed1 -24.1%, seed3 -23.9%, seed2 -18.3% (a 0.2-point gap between the two best)' from
    the seeds' validation solves report, or '' when it cannot be read."""
    try:
        table = load_table(path, "solves", strict=False)
    except SystemExit:
        return ""
    changes = []
    for c in table.get("cells", []):
        label = str(c.get("planner", "")) if isinstance(c, dict) else ""
        if label.startswith("NEO-seed"):
            rc = paired(c, "iterations_vs_reference").rc
            if is_number(rc):
                changes.append((rc, label[len("NEO-"):]))
    if len(changes) < 2:
        return ""
    changes.sort()
    text = ", ".join(f"{label} {pct(rc)}" for rc, label in changes)
    gap = 100 * abs(changes[1][0] - changes[0][0])
    return f"{text} (a {gap:.1f}-point gap between the two best)"
