"""Sweep directories as a pandas DataFrame (Debian's python3-pandas): warmstart.load_runs.

  import warmstart
  df = warmstart.load_runs(["out/paper/planning", "out/paper/planning-extra"])
  df.groupby(["scene", "planner"])["mean_iterations"].mean()

  scripts/load_runs.py DIR [DIR ...] [--csv FILE] [--allow-mixed]   # a summary, or the CSV

Pure Python (no warmstart._core): scripts/load_runs.py loads this file by its path, so that the
scripts work without the built package.

One row per flight (warmstart.flight/1 records), or per solved problem (warmstart.solves/1: the
run's fields, then the problem's prefixed "problem."), with the same columns as
`warmstart report DIR --format csv` (docs/formats.md, "CSV"): every scalar field, nested objects
flattened with "." (timing_breakdown_ms.rendering), a numeric array of at most 4 entries as one
column per entry (final_position.0), longer arrays (replan_log, path) left out; the identity
columns first, rows in the sweep's order. Several directories (the shards of one sweep, or
several sweeps) are merged; a torn final line (a sweep still running, or killed mid-append) is
skipped with a notice on stderr, while a malformed line elsewhere, or a run key seen twice, is an
error naming the file and line, as in `warmstart report`. Directories run under different rules
(flight, vehicle, controller, camera, map, optimizer sections, profile, preset, world generator,
solves settings) are refused, naming the keys and directories, unless allow_mixed=True
(--allow-mixed): the same rules as `warmstart report` (reports/protocol_check.h).
"""
import json
import os
import sys

MAX_EXPANDED_ARRAY = 4
LEADING_COLUMNS = ["sweep", "scene", "planner", "world_seed", "run_seed", "run_index", "success"]


def torn_final_line_notice(path):
    """What readers say of a runs.jsonl whose last line has no newline, as `warmstart report`."""
    return f"{path}: 1 torn final line ignored (the run will be redone by --resume)"


NOT_SET = "(not set)"
NOT_RULES = {"camera.num_threads"}  # changes no result


def dump(value):
    """A JSON value as text, as nlohmann::json::dump writes it (keys sorted, no spaces)."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def flatten_rules(value, prefix, out):
    """Objects flattened with "."; arrays and scalars are leaves, written as JSON text."""
    if isinstance(value, dict) and value:
        for key, child in value.items():
            flatten_rules(child, f"{prefix}.{key}" if prefix else key, out)
    elif prefix:
        out[prefix] = dump(value)


def rules_of_directory(directory, records):
    """(rules, planners_own, has_sweep_file, has_flight_configs) of one directory, as
    reports::RulesOfDirectory: sweep.json's experiment, world generator and (solves sweeps) its
    sections; the flight records' config keys on which every record of the directory agrees."""
    rules, own = {}, set()
    path = os.path.join(directory, "sweep.json")
    has_sweep_file = os.path.exists(path)
    if has_sweep_file:
        try:
            with open(path) as f:
                config = json.load(f)["config"]
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"{path}: config: expected the sweep's resolved config object ({e})")
        for key in ("experiment", "world_generator"):
            rules[key] = dump(config[key]) if key in config else NOT_SET
        if config.get("experiment") == "solves":
            for section in ("flight", "optimizer", "map"):
                if section in config:
                    flatten_rules(config[section], section, rules)
            solves = json.loads(json.dumps(config.get("solves", {})))
            if isinstance(solves.get("source_planner"), dict):
                solves["source_planner"].pop("label", None)
            flatten_rules(solves, "solves", rules)
    configs = []
    for record in records:
        if isinstance(record.get("config"), dict):
            flat = {}
            flatten_rules(record["config"], "", flat)
            configs.append(flat)
    for key in sorted({k for c in configs for k in c} - NOT_RULES):
        values = {c.get(key, NOT_SET) for c in configs}
        if len(values) == 1:
            rules["config." + key] = values.pop()
        else:
            own.add("config." + key)
    return rules, own, has_sweep_file, bool(configs)


def differing_rules(by_directory):
    """[(key, [(directory, value), ...])] for the keys in which the directories differ, as
    reports::DifferingRules. by_directory: [(directory, rules_of_directory(...))]."""
    keys = sorted({k for _, (rules, _, _, _) in by_directory for k in rules})
    differences = []
    for key in keys:
        from_records = key.startswith("config.")
        values = []
        for directory, (rules, own, has_sweep_file, has_configs) in by_directory:
            if not (has_configs if from_records else has_sweep_file) or key in own:
                continue
            values.append((directory, rules.get(key, NOT_SET)))
        if len({v for _, v in values}) > 1:
            differences.append((key, values))
    return differences


def check_same_rules(directories, records_by_directory):
    """Exits naming the differing keys when the directories were run under different rules."""
    if len(directories) < 2:
        return
    by_directory = [(d, rules_of_directory(d, records_by_directory[d])) for d in directories]
    differences = differing_rules(by_directory)
    if not differences:
        return
    lines = [f"  {key}: " + " ".join(f"{v} in {d};" for d, v in values)
             for key, values in differences]
    sys.exit("load_runs: the merged directories were run under different rules, so their "
             "records are not comparable:\n" + "\n".join(lines) +
             "\nfly them again under one config, or pass --allow-mixed (allow_mixed=True) to "
             "compare them anyway")


def read_records(directories, allow_mixed=False):
    """The records of every DIR/runs.jsonl, in the sweep's order; exits naming file and line on
    a malformed record or a run key recorded twice, and naming the keys when the directories
    were run under different rules (unless allow_mixed)."""
    records, seen = [], {}
    records_by_directory = {}
    for directory in directories:
        records_by_directory[directory] = []
        path = os.path.join(directory, "runs.jsonl")
        try:
            f = open(path, "rb")  # bytes: a torn line may end inside a UTF-8 character
        except OSError as e:
            sys.exit(f"{path}: cannot open ({e.strerror}; is {directory} a sweep directory?)")
        with f:
            for number, line in enumerate(f, 1):
                if not line.endswith(b"\n"):  # a sweep still running, or killed mid-append
                    print(torn_final_line_notice(path), file=sys.stderr)
                    break
                if not line.strip():
                    continue
                where = f"{path}:{number}"
                try:
                    record = json.loads(line.decode("utf-8"))
                except (UnicodeDecodeError, json.JSONDecodeError) as e:
                    sys.exit(f"{where}: not a JSON record ({e})")
                if not isinstance(record, dict) or not isinstance(record.get("schema"), str):
                    sys.exit(f"{where}: expected a run record with a \"schema\"")
                key = record.get("key")
                if key is not None:
                    if key in seen:
                        sys.exit(f"{where}: run {key} is already recorded at {seen[key]}")
                    seen[key] = where
                records.append(record)
                records_by_directory[directory].append(record)
    if not allow_mixed:
        check_same_rules(directories, records_by_directory)
    # The sweep's order (scenes and planners as configured), as `warmstart report`: parallel
    # jobs record in completion order. sorted() is stable, so merged directories keep theirs.
    records.sort(key=lambda r: r.get("sweep_index", 0) if isinstance(r.get("sweep_index"), int)
                 else 0)
    return records


def flatten(value, name="", skip=None, out=None):
    """The scalar leaves of a record as (column, value) pairs, keys sorted as the C++ export."""
    out = [] if out is None else out
    if isinstance(value, dict):
        for key in sorted(value):
            if not name and key == skip:
                continue
            flatten(value[key], f"{name}.{key}" if name else key, None, out)
    elif isinstance(value, list):
        numeric = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value)
        if value and numeric and len(value) <= MAX_EXPANDED_ARRAY:
            for i, x in enumerate(value):
                out.append((f"{name}.{i}", x))
    else:
        out.append((name, value))
    return out


def rows_of(records):
    rows = []
    for record in records:
        if record.get("schema") == "warmstart.solves/1":
            base = flatten(record, skip="problems")
            for problem in record.get("problems") or []:
                rows.append(dict(base + flatten(problem, "problem")))
        else:
            rows.append(dict(flatten(record)))
    return rows


def load_runs(directories, allow_mixed=False):
    """A pandas DataFrame of the sweep(s): one row per flight, or per solved problem."""
    return frame_of(read_records(directories, allow_mixed))


def frame_of(records):
    """The DataFrame of records already read (read_records), as load_runs gives it."""
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(f"load_runs needs pandas, missing from {sys.executable}: install it "
                          "with `apt install python3-pandas`") from None
    rows = rows_of(records)
    columns = []
    for row in rows:
        for column in row:
            if column not in columns:
                columns.append(column)
    ordered = [c for c in LEADING_COLUMNS if c in columns]
    ordered += [c for c in columns if c not in ordered]
    return pd.DataFrame(rows, columns=ordered)
