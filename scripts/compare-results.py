#!/usr/bin/env python3
"""Runs one `kirchhoff` program on a fixed set of problems and writes every output, timings
removed, so that two builds can be compared bit for bit (a refactoring must change nothing).

Usage:
  scripts/compare-results.py record PROGRAM OUT_DIR [--random N]
  scripts/compare-results.py compare OUT_DIR_A OUT_DIR_B
`record` runs: solve --json (double, 113 and 256 bits, --samples 8) on every example and on N
random problems of the four kinds (seeded, default 300), eval --json on the closed-form example,
a basin map of the paper's L = 10 example (16 x 16, every stage set), a continuation in the length
and a two-rod scene. Keys named `seconds` (and CSV columns of that name) are dropped; everything
else is kept as the program printed it. `compare` lists every file that differs (exit 1 if any).
"""
import csv, io, json, math, os, random, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMING_KEYS = {"seconds", "median_ns", "starts_per_second", "wall_seconds"}


def strip_timings(value):
    if isinstance(value, dict):
        return {k: strip_timings(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [strip_timings(v) for v in value]
    return value


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def random_frame(rng):
    a = unit([rng.gauss(0, 1) for _ in range(3)])
    t = [rng.gauss(0, 1) for _ in range(3)]
    d = sum(x * y for x, y in zip(a, t))
    b = unit([x - d * y for x, y in zip(t, a)])
    return a, b


def random_problem(rng, index):
    kind = ["clamped-loaded", "clamped-position", "clamped-pinned", "clamped-clamped"][index % 4]
    length = rng.choice([1.0, 3.0, 10.0])
    d1, d2 = random_frame(rng)
    p = {"kind": kind, "rod": {"length": length, "twist_ratio": rng.choice([0.8, 1.0, 0.6])},
         "left": {"position": [0, 0, 0], "d1": d1, "d2": d2}}
    if kind == "clamped-loaded":
        p["right"] = {"force": [rng.uniform(-2, 2) / length**2 for _ in range(3)],
                      "moment": [rng.uniform(-2, 2) / length for _ in range(3)]}
    else:
        r = rng.uniform(0.2, 0.95) * length
        p["right"] = {"position": [r * x for x in unit([rng.gauss(0, 1) for _ in range(3)])]}
        if kind == "clamped-position":
            p["tension"] = rng.uniform(0.1, 3.0) / length**2
        if kind == "clamped-clamped":
            e1, e2 = random_frame(rng)
            p["right"]["d1"], p["right"]["d2"] = e1, e2
    return p


def run(program, args, out_path):
    proc = subprocess.run([program] + args, capture_output=True, text=True, timeout=600)
    text = proc.stdout
    try:
        text = json.dumps(strip_timings(json.loads(text)), indent=1, sort_keys=True)
    except ValueError:
        pass
    with open(out_path, "w") as f:
        f.write(f"exit {proc.returncode}\n{text}\n")


def csv_without_timings(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    if not rows:
        return ""
    keep = [i for i, name in enumerate(rows[0]) if name not in TIMING_KEYS]
    out = io.StringIO()
    csv.writer(out).writerows([[r[i] for i in keep if i < len(r)] for r in rows])
    return out.getvalue()


def collect_dir(program_dir, dest):
    """Copies the text outputs of a command's --out directory, timings removed."""
    for name in sorted(os.listdir(program_dir)):
        src = os.path.join(program_dir, name)
        if name.endswith(".csv"):
            text = csv_without_timings(src)
        elif name.endswith(".json"):
            with open(src) as f:
                text = json.dumps(strip_timings(json.load(f)), indent=1, sort_keys=True)
        elif name.endswith((".vtp", ".obj")):
            with open(src) as f:
                text = f.read()
        else:
            continue
        with open(dest + "." + name, "w") as f:
            f.write(text)


def record(program, out, n_random):
    os.makedirs(out, exist_ok=True)
    problems_dir = os.path.join(out, "problems")
    os.makedirs(problems_dir, exist_ok=True)
    examples = os.path.join(ROOT, "examples")
    files = [os.path.join(examples, f) for f in sorted(os.listdir(examples))
             if f.endswith(".json") and f != "paper_closed_form.json"]
    rng = random.Random(20261224)
    for i in range(n_random):
        path = os.path.join(problems_dir, f"random_{i:03d}.json")
        with open(path, "w") as f:
            json.dump(random_problem(rng, i), f)
        files.append(path)
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        for bits in ([53, 113, 256] if "random" not in name else [53]):
            run(program, ["solve", path, "--json", "--precision", str(bits), "--samples", "8"],
                os.path.join(out, f"solve_{name}_{bits}.txt"))
    run(program, ["eval", os.path.join(examples, "paper_closed_form.json"), "--json"],
        os.path.join(out, "eval_paper.txt"))
    run(program, ["eval", os.path.join(examples, "paper_closed_form.json"), "--json", "--precision", "256"],
        os.path.join(out, "eval_paper_256.txt"))
    for stages in ["ceres", "simplex", "simplex,ceres"]:
        d = os.path.join(out, "work", "basin_" + stages.replace(",", "_"))
        subprocess.run([program, "basin", os.path.join(examples, "paper_L10.json"), "--vary",
                        "M3=-2:2,P=-2:2", "--grid", "16x16", "--stages", stages, "--threads", "2",
                        "--out", d], capture_output=True, timeout=900)
        collect_dir(d, os.path.join(out, "basin_" + stages.replace(",", "_")))
    d = os.path.join(out, "work", "continue")
    subprocess.run([program, "continue", os.path.join(examples, "paper_L20_positive.json"), "--param",
                    "length", "--to", "30", "--at", "25,30", "--out", d], capture_output=True, timeout=900)
    collect_dir(d, os.path.join(out, "continue"))
    d = os.path.join(out, "work", "scene")
    subprocess.run([program, "scene", os.path.join(examples, "scenes", "two_rods.json"), "--out", d],
                   capture_output=True, timeout=900)
    collect_dir(d, os.path.join(out, "scene"))


def compare(a, b):
    names = sorted(n for n in set(os.listdir(a)) | set(os.listdir(b))
                   if os.path.isfile(os.path.join(a, n)) or os.path.isfile(os.path.join(b, n)))
    differ = 0
    for n in names:
        pa, pb = os.path.join(a, n), os.path.join(b, n)
        if not (os.path.isfile(pa) and os.path.isfile(pb)):
            print(f"only in one: {n}")
            differ += 1
            continue
        with open(pa) as fa, open(pb) as fb:
            if fa.read() != fb.read():
                print(f"differs: {n}")
                differ += 1
    print(f"{len(names)} files compared, {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "record":
        n = int(sys.argv[sys.argv.index("--random") + 1]) if "--random" in sys.argv else 300
        record(os.path.abspath(sys.argv[2]), sys.argv[3], n)
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
