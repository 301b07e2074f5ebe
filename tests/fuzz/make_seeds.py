#!/usr/bin/env python3
"""Seed corpora of the fuzz targets (tests/fuzz/fuzz_targets.hpp), written to OUT/<target>/.

  reader       every JSON file of examples/ and every ```json block of docs/problem-format.md,
               and one file of each problem kind;
  closed_form  every rod of tests/data/reference_states.txt (double, and MPFR at 24 and 80 bits),
               and the rod of examples/paper_closed_form.json;
  solve        the paper's problems (examples/paper_L*.json) and one problem of each other kind.

Numbers are written in byte_source.hpp's format: tag 0, then the 8 bytes of the double.
Usage: make_seeds.py SOURCE_DIR OUT_DIR
"""
import json
import pathlib
import re
import struct
import sys


def num(x):
    return b"\x00" + struct.pack("<d", float(x))


def write(folder, name, data):
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data)


def reader_seeds(src, out):
    folder = out / "reader"
    for path in sorted((src / "examples").rglob("*.json")):
        write(folder, path.name, path.read_bytes())
    text = (src / "docs" / "problem-format.md").read_text()
    for i, block in enumerate(re.findall(r"```json\n(.*?)```", text, re.S)):
        write(folder, f"doc_{i}.json", block.encode())
    rod = '"rod": {"length": 2, "twist_ratio": 0.8}, "left": {"position": [0, 0, 0], "d1": [1, 0, 0], "d2": [0, 1, 0]}'
    kinds = {
        "position": '"kind": "clamped-position", %s, "right": {"position": [0.2, 0.1, 1.5]}, "tension": 0.5' % rod,
        "pinned": '"kind": "clamped-pinned", %s, "right": {"position": [0.2, 0.1, 1.5]}' % rod,
        "clamped": '"kind": "clamped-clamped", %s, "right": {"position": [0.2, 0.1, 1.5], '
                   '"d1": [1, 0, 0], "d2": [0, 1, 0]}, "solver": {"precision_bits": 80}' % rod,
    }
    for name, body in kinds.items():
        write(folder, f"kind_{name}.json", ("{%s}" % body).encode())


def closed_form_seeds(src, out):
    folder = out / "closed_form"
    rods = {}
    for line in (src / "tests" / "data" / "reference_states.txt").read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        fields = line.split()
        rods.setdefault(tuple(fields[:8]), []).append(fields[8])
    for i, (params, s) in enumerate(rods.items()):
        body = b"".join(num(p) for p in params) + bytes([len(s) - 1]) + b"".join(num(x) for x in s)
        write(folder, f"reference_{i}", b"\x00" + body)
        if i < 4:  # MPFR at 24 bits (precision byte 3) and at 80 bits (byte 3 + 4 * 56)
            write(folder, f"reference_{i}_mpfr24", b"\x03" + body)
            write(folder, f"reference_{i}_mpfr80", bytes([3 + 4 * 56]) + body)
    spec = json.loads((src / "examples" / "paper_closed_form.json").read_text())
    it, ini = spec["integrals"], spec["initial"]
    params = [spec["rod"]["twist_ratio"], it["F"], it["Mz"], it["M3"], it["P"], ini["z0"], ini["alpha0"], ini["gamma0"]]
    body = b"".join(num(p) for p in params) + bytes([3]) + b"".join(num(x) for x in spec["s"][:4])
    write(folder, "paper", b"\x00" + body)


def frame_raw(d1, d2):
    return b"\x00" + b"".join(num(x) for x in list(d1) + list(d2))


def solve_options(stages=0b0011, max_evaluations=40, steps=4):
    return bytes([stages, max_evaluations - 1, steps - 1])


def solve_seeds(src, out):
    folder = out / "solve"
    for path in sorted((src / "examples").glob("paper_L*.json")):
        p = json.loads(path.read_text())
        rod, left, right = p["rod"], p["left"], p["right"]
        body = bytes([0, 0x10]) + num(rod["length"]) + num(rod["young_modulus"]) + num(rod["poisson_ratio"])
        body += num(rod["radius"]) + b"".join(num(x) for x in left["position"]) + frame_raw(left["d1"], left["d2"])
        body += b"".join(num(x) for x in right["force"] + right["moment"])
        body += bytes([0b11]) + num(p["start"]["M3"]) + num(p["start"]["P"])  # start M3, P
        body += num(p["start"]["M3"]) + num(p["start"]["P"])  # x of the residual
        write(folder, path.stem, body + solve_options())
    scaled = num(2) + num(0.8) + num(0) + num(0) + num(0) + frame_raw((1, 0, 0), (0, 1, 0))
    tip = num(0.2) + num(0.1) + num(1.5)
    # clamped-position (kind 1): tension; pinned (2); clamped (3): the right frame by two angles.
    write(folder, "position", bytes([0, 1]) + scaled + tip + num(0.5) + bytes([0]) + num(0) * 4 + solve_options())
    write(folder, "pinned", bytes([0, 2]) + scaled + tip + bytes([0]) + num(0) * 6 + solve_options(0b0111))
    write(folder, "clamped", bytes([0, 3]) + scaled + tip + bytes([1]) + num(0.1) + num(0.2) + bytes([0]) +
          num(0) * 6 + solve_options(0b1011))
    write(folder, "loaded_mpfr", bytes([7 + 8 * 16, 0]) + scaled + num(0) + num(0) + num(-0.5) + num(0.1) +
          num(0) + num(0.2) + bytes([0]) + num(0.1) + num(-0.1))


def main():
    src, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    reader_seeds(src, out)
    closed_form_seeds(src, out)
    solve_seeds(src, out)
    for target in ("reader", "closed_form", "solve"):
        print(f"{target}: {len(list((out / target).iterdir()))} seeds")


if __name__ == "__main__":
    main()
