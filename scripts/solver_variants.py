"""The solvers of the solver-sensitivity study (issue 28), in one place.

Each variant is a name, a one-line description and the planner overrides that select it
({"optimizer": {...}, "flight": {...}}). scripts/make_solver_sensitivity_config.py writes the
sweep config from this list; scripts/solver_sensitivity.py reads the names back from the labels
("<planner>|<solver>").
"""

REFERENCE_TERMINATION = {
    "algorithm": "scipy_lbfgsb",
    "gradient_tolerance": 1e-4,
    "relative_cost_tolerance": 1e-4,
    "memory": 10,
    "max_line_search": 20,
    "max_iterations": 15000,
}

VARIANTS = [
    ("default", "this project's solver (LBFGSpp, bracketing line search, trapezoid samples, "
                "the map's interpolated distance, exact time gradient, retry tolerance 10)", {}),
    ("reference", "the reference implementation: optimizer preset reference + retry tolerance 5",
     {"optimizer": {"preset": "reference"}, "flight": {"retry": "reference"}}),
    ("termination", "alone: SciPy L-BFGS-B termination (ftol = gtol = 1e-4, memory 10, "
                    "20 trials, More-Thuente, first step 1/|g|)",
     {"optimizer": dict(REFERENCE_TERMINATION)}),
    ("sampling", "alone: int(T/0.1) samples every 0.1 s, end weights 0.5 (exact time gradient "
                 "of those samples)", {"optimizer": {"sampling": "fixed_step"}}),
    ("time-gradient", "alone on top of the reference sampling: the reference's time gradient",
     {"optimizer": {"sampling": "fixed_step", "time_gradient": "reference"}}),
    ("distance", "alone: the reference's unsigned nearest-cell distance grid, unscaled "
                 "central-difference gradient", {"optimizer": {"distance": "reference_grid"}}),
    ("retry-tol-5", "alone: the retry protocol's tolerance 5 (the reference's launch config)",
     {"flight": {"retry": "reference"}}),
    ("tol-1e-2", "default with gradient and relative cost tolerances 1e-2",
     {"optimizer": {"gradient_tolerance": 1e-2, "relative_cost_tolerance": 1e-2}}),
    ("tol-1e-3", "default with tolerances 1e-3",
     {"optimizer": {"gradient_tolerance": 1e-3, "relative_cost_tolerance": 1e-3}}),
    ("tol-1e-6", "default with tolerances 1e-6",
     {"optimizer": {"gradient_tolerance": 1e-6, "relative_cost_tolerance": 1e-6}}),
    ("memory-5", "default with memory 5", {"optimizer": {"memory": 5}}),
    ("memory-10", "default with memory 10", {"optimizer": {"memory": 10}}),
    ("memory-20", "default with memory 20", {"optimizer": {"memory": 20}}),
    ("first-step-scaled", "default with each later line search's first trial step scaled from "
                          "the previous iteration (Nocedal & Wright eq. 3.60)",
     {"optimizer": {"first_step": "scaled"}}),
]
# The default's tolerances are 1e-4 and its memory 8: "tol-1e-4" is the default row.

PLANNERS = [("Baseline", "uniform"), ("Geo", "astar"), ("NEO", "neural"), ("Previous", "previous")]
