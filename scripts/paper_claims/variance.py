"""Variance between and within worlds (scripts/variance_components.py --json)."""
import os

from .formatting import share
from .loading import load_script_json


def variance_section(path):
    data = load_script_json(path, "variance-components", "warmstart.variance-components/1",
                            "scripts/variance_components.py --json")
    shares = data.get("mean_within_share_of_paired") or {}
    material = data.get("material") or []
    out = ["## Variance between and within worlds\n"]
    text = ", ".join(f"{name} {share(v, 0)}" for name, v in shares.items())
    out.append(
        f"Share of the variance of the paired {data.get('candidate')} - {data.get('reference')} "
        f"differences that lies within worlds (between run seeds of the same world), mean over "
        f"the scenes: {text}. " + (
            f"**Material** (at least {share(data.get('material_share'), 0)} for "
            f"{', '.join(material)}): one run seed does not stand for a world, so the paper "
            "presets fly 3 run seeds per world (paper-planning.json: Baseline, NEO, Previous; "
            "20 world seeds became 10 x 3 run seeds to stay within the time budget) and the "
            "cluster statistics treat a world's flights as one unit."
            if material else "Not material: the paper presets keep one run seed per world.")
        + f" Per scene and quantity: [`{os.path.basename(path).replace('.json', '.md')}`]"
          f"({os.path.basename(path).replace('.json', '.md')}).\n")
    return "\n".join(out)
