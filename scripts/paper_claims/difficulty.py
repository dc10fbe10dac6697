"""Scene difficulty: this project's scenes vs the paper's worlds (scripts/scene_difficulty.py
--out-json)."""
import os

from .formatting import is_number, mean, pct
from .loading import load_script_json


def plural(n, word):
    return f"{n} {word}" + ("" if n == 1 else "s")


def count_verdicts(scenes, directed):
    """(per scene [(name, counts)], comparisons where the paper is harder per measure, total
    counts) over the measures with a difficulty direction."""
    per_scene, harder_in = [], {}
    total = {"paper harder": 0, "paper easier": 0, "in range": 0}
    for name, s in scenes.items():
        comparison = (s or {}).get("comparison") or {}
        n = {"paper harder": 0, "paper easier": 0, "in range": 0}
        for key, c in comparison.items():
            if key in directed and isinstance(c, dict) and c.get("verdict") in n:
                n[c["verdict"]] += 1
                if c["verdict"] == "paper harder":
                    harder_in.setdefault(key, []).append(c)
        if sum(n.values()):
            per_scene.append((name, n))
            for k in total:
                total[k] += n[k]
    return per_scene, harder_in, total


def most_frequent_harder(harder_in, measures, per_scene):
    """The sentence on the measure where the paper's world is most often beyond every seed."""
    key = max(harder_in, key=lambda k: (len(harder_in[k]), -list(measures).index(k)))
    rel = [c["paper"] / c["ours_mean"] - 1 for c in harder_in[key]
           if is_number(c.get("paper")) and is_number(c.get("ours_mean")) and c["ours_mean"]]
    label = measures[key].get("label", key)
    return (
        f"The most frequent such difference is the {label}: the paper's world lies beyond "
        f"all the seeds, on the harder side, in "
        f"{len(harder_in[key])} of {plural(len(per_scene), 'scene')}"
        + (f", its value {pct(mean(rel))} against the seeds' mean on average (mean over "
           "those scenes)" if rel else "") + ".")


def scene_difficulty_section(path):
    """Two to four sentences from scripts/scene_difficulty.py's JSON
    (warmstart.scene-difficulty/1): on how many measures the paper's worlds are harder or
    easier than all of this project's seeds, per scene, and the most consistent difference."""
    data = load_script_json(path, "scene-difficulty", "warmstart.scene-difficulty/1",
                            "scripts/scene_difficulty.py --out-json")
    out = ["## Scene difficulty: this project's scenes vs the paper's worlds\n"]
    measures = {m.get("key"): m for m in data.get("measures") or [] if isinstance(m, dict)}
    directed = {k for k, m in measures.items() if m.get("harder_when") in (1, -1)}
    scenes = data.get("scenes") if isinstance(data.get("scenes"), dict) else {}
    seeds = data.get("seeds") if isinstance(data.get("seeds"), list) else []
    per_scene, harder_in, total = count_verdicts(scenes, directed)
    if not per_scene:
        out.append(f"`{path}` compares no scene with a measured paper world: not measured.\n")
        return "\n".join(out)
    compared = sum(total.values())
    text = [
        f"At the flight plane, over {plural(len(per_scene), 'scene')} "
        f"({plural(len(seeds), 'world seed')} each) and {compared} scene-measure comparisons "
        f"with a difficulty direction, the paper's world is harder than every one of this "
        f"project's seeds in {total['paper harder']}, easier than every seed in "
        f"{total['paper easier']} and within the seeds' range in {total['in range']}."]
    harder_more = sum(1 for _, n in per_scene if n["paper harder"] > n["paper easier"])
    easier_more = sum(1 for _, n in per_scene if n["paper easier"] > n["paper harder"])
    text.append(
        "Per scene, measures on which it is harder / easier than every seed: " +
        ", ".join(f"{s} {n['paper harder']}/{n['paper easier']}" for s, n in per_scene) +
        f"; harder on more in {harder_more} of {plural(len(per_scene), 'scene')}, easier on "
        f"more in {easier_more}.")
    if harder_in:
        text.append(most_frequent_harder(harder_in, measures, per_scene))
    text.append("These are geometric measures only; they do not by themselves say how much of a "
                "success-rate gap the geometry explains.")
    out.append(" ".join(text))
    out.append("")
    base = os.path.splitext(os.path.basename(path))[0]
    out.append(f"Source: `{path}` ([`{base}.md`]({base}.md) has every measure, scene and seed, "
               "and what the paper's text and the reference implementation's generator say): "
               "each scene's worlds generated here for every seed, measured beside the "
               "reference repository's world file of the same scene; \"harder than every "
               "seed\" means beyond the seeds' whole range in the direction that makes "
               "planning from the straight line harder.\n")
    return "\n".join(out)
