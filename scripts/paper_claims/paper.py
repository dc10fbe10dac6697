"""The paper's published numbers: Table planning_results (scenes 1-9; Baseline, Geo, NEO) and
Table tracking_err, and the relative changes the paper claims."""
from .formatting import mean


# The paper's Table "planning_results" (scenes 1-9; Baseline, Geo, NEO).
PAPER_SCENES = ["poles", "forest", "bricks", "random-4", "random-5", "random-6", "random-7",
                "random-8", "random-9"]
PAPER = {
    "Baseline": {
        "success": [0.9, 0.75, 0.6, 0.95, 1.0, 0.9, 0.65, 0.95, 0.95],
        "cost": [39.1, 35.9, 35.6, 38.2, 38.7, 37.9, 37.8, 38.1, 38.2],
        "replan_time_s": [0.179, 0.169, 0.201, 0.137, 0.119, 0.157, 0.191, 0.202, 0.163],
        "iterations": [10.6, 10.1, 9.81, 11.3, 11.5, 11.5, 10.2, 10.2, 9.81],
    },
    "Geo": {
        "success": [0.85, 0.65, 0.7, 1.0, 0.95, 1.0, 0.7, 0.9, 0.75],
        "cost": [37.5, 36.3, 37.5, 36.3, 37.8, 39, 39.6, 37.8, 37.3],
        "replan_time_s": [0.151, 0.168, 0.192, 0.134, 0.136, 0.142, 0.18, 0.184, 0.17],
        "iterations": [11.6, 10, 9.88, 12.6, 12.6, 11.4, 9.94, 10.2, 9.38],
    },
    "NEO": {
        "success": [0.9, 0.8, 0.65, 0.95, 0.9, 0.85, 0.85, 0.8, 0.95],
        "cost": [36.8, 37.2, 37.1, 39, 39.1, 38.2, 37.4, 39, 39],
        "replan_time_s": [0.119, 0.132, 0.143, 0.0923, 0.0893, 0.117, 0.144, 0.171, 0.12],
        "iterations": [8.46, 8.25, 8.12, 9.01, 8.86, 9.29, 8.04, 8.4, 7.55],
    },
}
PAPER_FLIGHTS_PER_CELL = 20
# The paper's Table "tracking_err": (position RMSE m, velocity RMSE m/s), dTf = 0 s and 1 s.
PAPER_TRACKING = {
    "poles": {"without": (0.23, 0.21), "with": (0.13, 0.08)},
    "forest": {"without": (0.28, 0.26), "with": (0.16, 0.12)},
    "bricks": {"without": (0.21, 0.19), "with": (0.10, 0.07)},
}


def paper_change(metric_name):
    return mean(PAPER["NEO"][metric_name]) / mean(PAPER["Baseline"][metric_name]) - 1
