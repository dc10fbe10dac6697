"""Small helpers shared by the report scripts (plot_report.py, html_report.py)."""
import math


def ordered(values):
    """The distinct values in order of first appearance."""
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def wilson(successes, n, z=1.96):
    """The Wilson score interval of a success rate (95% for z = 1.96); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def box_corners(o):
    """The top view of a box obstacle (a warmstart.world/1 entry): its 4 corners (x, y),
    turned by its yaw."""
    cx, cy = o["center"][0], o["center"][1]
    sx, sy = o["size"][0] / 2, o["size"][1] / 2
    c, s = math.cos(o.get("yaw", 0.0)), math.sin(o.get("yaw", 0.0))
    return [(cx + c * x - s * y, cy + s * x + c * y)
            for x, y in ((-sx, -sy), (sx, -sy), (sx, sy), (-sx, sy))]
