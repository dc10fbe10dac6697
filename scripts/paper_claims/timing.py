"""Timing: the machine and the step times recorded by scripts/reproduce-paper.sh."""
import os
import re


def timing_section(path):
    out = ["## Timing\n"]
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        out.append(f"`{path}`: not readable ({e.strerror}).\n")
        return "\n".join(out)
    facts = [line.strip() for line in text.splitlines() if line.strip().startswith("- ")]
    total = None
    for line in text.splitlines():
        m = re.match(r"\|\s*\**total\**\s*\|\s*\**([0-9.]+)", line.strip(), re.I)
        if m:
            total = float(m.group(1))
    out.extend(facts)
    if total is not None:
        out.append(f"- total: {total:.0f} s ({total / 3600:.2f} h)")
    out.append(f"\nStep by step: [`{os.path.basename(path)}`]({os.path.basename(path)}).\n")
    return "\n".join(out)
