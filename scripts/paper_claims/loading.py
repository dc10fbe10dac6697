"""Reading the inputs: `warmstart report` JSON tables (bare or wrapped), the JSON of the
project's scripts (checked by schema), and the 'not measured' section of a missing file."""
import json
import os
import sys


def optional_section(path, title, build):
    """build() when the file `path` exists, else a section `title` saying it was not measured."""
    if os.path.exists(path):
        return build()
    return f"## {title}\n\n`{path}` not found: not measured.\n"


def load_script_json(path, what, schema, producer):
    """A script's JSON output with its schema; exits naming the file and what was expected."""
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{path}: cannot read the {what} JSON ({e})")
    if not isinstance(data, dict) or data.get("schema") != schema:
        sys.exit(f"{path}: expected schema '{schema}' ({producer})")
    return data


def load_table(path, name, strict=True):
    """The warmstart.report/1 object of table `name` in `path` (bare or wrapped); a different
    "table" name is an error when strict, else a warning."""
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"{path}: cannot read a JSON report ({e})")
    if isinstance(data, dict) and "cells" not in data:
        if isinstance(data.get(name), dict):
            data = data[name]
        else:
            tables = [v for v in data.values() if isinstance(v, dict) and "cells" in v]
            if len(tables) == 1:
                data = tables[0]
    if not isinstance(data, dict):
        sys.exit(f"{path}: expected a JSON object (warmstart.report/1), got {type(data).__name__}")
    if data.get("table") not in (None, name):
        message = (f"{path}: a {data.get('table')!r} table, expected {name!r} "
                   f"(`warmstart report DIR --table {name} --format json`)")
        if strict:
            sys.exit(message)
        print("warning: " + message, file=sys.stderr)
    schema = data.get("schema")
    if schema is not None and schema != "warmstart.report/1":
        print(f"warning: {path}: schema {schema!r}, expected 'warmstart.report/1'", file=sys.stderr)
    return data
