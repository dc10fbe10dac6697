"""A small reader of OMPL's benchmark log grammar (doc/markdown/benchmark.md), for the export
tests: it parses what `warmstart report --format ompl-log` writes the way
ompl_benchmark_statistics.py does (whitespace tokens at fixed positions, "; "-separated run
values, ","/";"-separated progress samples) and fails loudly on anything else."""


class LogError(Exception):
    pass


def read_log(path):
    with open(path) as f:
        lines = f.read().split("\n")
    pos = 0

    def line():
        nonlocal pos
        if pos >= len(lines):
            raise LogError(f"{path}: ends early")
        pos += 1
        return lines[pos - 1]

    def expect_count(text, *words):
        tokens = text.split()
        if tokens[1:] != list(words):
            raise LogError(f"{path}:{pos}: expected 'N {' '.join(words)}', got {text!r}")
        return int(tokens[0])

    def block():
        if not line().startswith("<<<|"):
            raise LogError(f"{path}:{pos}: expected <<<|")
        content = []
        while True:
            text = line()
            if text.startswith("|>>>"):
                return "\n".join(content)
            content.append(text)

    exp = {}
    tokens = line().split()
    if len(tokens) < 3 or tokens[1] != "version":
        raise LogError(f"{path}:1: expected '<name> version <v>'")
    exp["version"] = f"{tokens[0]} {tokens[-1]}"
    text = line()
    if not text.startswith("Experiment "):
        raise LogError(f"{path}:{pos}: expected 'Experiment <name>'")
    exp["name"] = text.split()[-1]
    exp["hostname"] = line().split()[-1]
    exp["date"] = " ".join(line().split()[2:])
    exp["setup"] = block()
    exp["cpuinfo"] = block()
    exp["seed"] = int(line().split()[0])
    exp["timelimit"] = float(line().split()[0])
    exp["memorylimit"] = float(line().split()[0])
    exp["runcount"] = expect_count(line(), "runs", "per", "planner")
    exp["totaltime"] = float(line().split()[0])
    exp["enums"] = {}
    for _ in range(expect_count(line(), "enum", "types")):
        name, *values = line().split("|")
        exp["enums"][name] = values
    exp["planners"] = []
    for _ in range(expect_count(line(), "planners")):
        planner = {"name": line(), "settings": {}}
        for _ in range(expect_count(line(), "common", "properties")):
            key, value = line().split(" = ", 1)
            planner["settings"][key] = value
        props = [line().rsplit(" ", 1) for _ in range(expect_count(line(), "properties", "for",
                                                                    "each", "run"))]
        planner["properties"] = [(name, kind) for name, kind in props]
        runs = []
        for _ in range(expect_count(line(), "runs")):
            values = line().split("; ")[:-1]
            if len(values) != len(props):
                raise LogError(f"{path}:{pos}: {len(values)} values for {len(props)} properties")
            runs.append(dict(zip([p[0] for p in props], values)))
        planner["runs"] = runs
        text = line()
        planner["progress"] = []
        if text != ".":
            names = [line().rsplit(" ", 1)[0]
                     for _ in range(expect_count(text, "progress", "properties", "for", "each",
                                                 "run"))]
            for _ in range(expect_count(line(), "runs")):
                samples = []
                for sample in line().split(";")[:-1]:
                    values = sample.split(",")[:-1]
                    if len(values) != len(names):
                        raise LogError(f"{path}:{pos}: a progress sample of {len(values)} values")
                    samples.append(dict(zip(names, values)))
                planner["progress"].append(samples)
            if line() != ".":
                raise LogError(f"{path}:{pos}: expected '.' after the planner")
        exp["planners"].append(planner)
    return exp
