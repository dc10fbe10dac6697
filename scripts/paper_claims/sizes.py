"""The network-size study on validation worlds: its table and trade-off figure."""
import json
import os

from .formatting import NAN, fmt, is_number, md_cell, num, pct
from .paired import change_text, paired
from .solves import solves_cell


def sizes_rows(table, config_path, reference):
    """One row per network of the size study: label, parameters (from the model card beside the
    model file the sweep config names), the initializer time and the changes vs reference."""
    try:
        with open(config_path) as f:
            planners = json.load(f).get("planners", [])
    except (OSError, ValueError):
        planners = []
    rows = []
    for planner in planners:
        label = planner.get("label")
        model = (planner.get("params") or {}).get("model_path")
        c = solves_cell(table, label)
        if label == reference or c is None or not model:
            continue
        params = NAN
        try:
            with open(os.path.splitext(model)[0] + ".json") as f:
                params = json.load(f).get("model", {}).get("parameter_count", NAN)
        except (OSError, ValueError):
            pass
        rows.append({"label": label, "params": params, "init_ms": num(c.get("init_ms_mean")),
                     "iterations": paired(c, "iterations_vs_reference"),
                     "time": paired(c, "time_vs_reference"),
                     "opt_us_per_iteration": num(c.get("opt_us_per_iteration")), "cell": c})
    return rows


def tradeoff_figure(rows, ref, path):
    """Iteration reduction against initializer time for each network of the size study, with the
    break-even lines of the reference's total time: above a line, a network would be faster."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ref_total, ref_iters = num(ref.get("total_ms_mean")), num(ref.get("total_iterations_mean"))
    xs = [r["init_ms"] for r in rows if is_number(r["init_ms"])]
    x_max = max(xs + [ref_total * 0.5]) * 1.3
    grid = [x_max * i / 100 for i in range(101)]
    lines = [("NEO iterations at Baseline's cost per iteration",
              num(ref.get("opt_us_per_iteration")), "--")]
    for r in rows:
        if r["label"] == "NEO-default":
            lines.append(("at the default network's cost per iteration",
                          r["opt_us_per_iteration"], ":"))
    for text, us_it, style in lines:
        if is_number(us_it) and us_it > 0:
            ys = [100 * (1 - (ref_total - x) * 1e3 / (us_it * ref_iters)) for x in grid]
            ax.plot(grid, ys, style, color="gray", label="break-even, " + text)
    for r in rows:
        y = -100 * r["iterations"].rc if is_number(r["iterations"].rc) else NAN
        size = 30 + 120 * (r["params"] / 1e5 if is_number(r["params"]) else 0.3)
        ax.scatter([r["init_ms"]], [y], s=size, zorder=3)
        params = f"{r['params'] / 1e3:.0f}k" if is_number(r["params"]) else "?"
        ax.annotate(f"{r['label']} ({params} params)\ntotal {pct(r['time'].rc)}",
                    (r["init_ms"], y), textcoords="offset points", xytext=(6, -4), fontsize=7)
    ax.set_xlabel("initializer time per replan (ms, mean; depth downsampling + network)")
    ax.set_ylabel("iterations saved vs Baseline (%, primary)")
    ax.set_xlim(0, x_max)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("Network size vs iterations saved vs total time (validation worlds)", fontsize=9)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def sizes_subsection(path, table, config_path, figure_path, figure_link):
    out = ["### Network size vs iterations saved vs total time (validation worlds; exploratory)\n",
           "**Exploratory**: one training seed per size, while the spread between training "
           "seeds (the section above) is as large as the differences between the sizes; no "
           "size is claimed better than another from it.\n"]
    reference = table.get("reference") or "Baseline"
    rows = sizes_rows(table, config_path, reference)
    ref = solves_cell(table, reference)
    if not rows or ref is None:
        out.append(f"`{path}`: no networks with model cards: not measured.\n")
        return "\n".join(out)
    out.append(f"| network | parameters | initializer (ms, mean) | iterations vs {reference}, "
               f"primary | total time vs {reference}, primary | optimizer us / iteration |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for r in rows:
        params = f"{r['params']:.0f}" if is_number(r["params"]) else "-"
        out.append(f"| {r['label']} | {params} | {fmt(r['init_ms'], 4)} | "
                   f"{md_cell(change_text(r['iterations']))} | {md_cell(change_text(r['time']))} | "
                   f"{fmt(r['opt_us_per_iteration'], 2)} |")
    out.append("")
    if figure_path:
        try:
            tradeoff_figure(rows, ref, figure_path)
            out.append(f"![trade-off]({figure_link})\n")
        except ImportError:
            out.append("(matplotlib is missing: no figure.)\n")
    out.append(
        f"Source: `{path}` (`benchmarks/configs/{os.path.basename(config_path)}`): the "
        "replanning problems of expert flights in the validation worlds (poles 181-188), never "
        "the test worlds, solved under the same timing protocol by Baseline and by networks of "
        "three sizes trained by the same command on the same data (`models/README.md`). The "
        "figure's lines are the break-even of the reference's mean total time there: a network "
        "above a line would be faster than the reference.\n")
    return "\n".join(out)
