#!/usr/bin/env python3
"""Writes example scenes of hair strands clamped on a scalp, for `kirchhoff scene`.

The scalp is a sphere of radius 8 cm centred at the origin (z up). Each strand is a human hair of
Shu & Weber's example (cgs units: E = 3.89e10 dyn/cm^2, nu = 0.25, radius 0.005 cm, so
EI = E pi r^4 / 4 = 19.1 dyn cm^2), clamped at a point of the scalp with d3 along the outward normal,
d1 the horizontal tangent z x n / |z x n| and d2 = d3 x d1. Its own weight (density 1.3 g/cm^3,
g = 981 cm/s^2: w = 0.100 dyn/cm) is replaced by the end load that gives the same small-deflection
tip sag of a cantilever: P = 3 w L / 8, pointing down (clamped-loaded, no end moment).

Layouts (both deterministic for a given --seed):
  patch  a 10 x 10 grid (or --strands = n^2) on the side of the head, polar angles 60..85 degrees
         and azimuths -15..15 degrees, lengths 8..12 cm;
  head   Fibonacci points on the cap of polar angles 35..115 degrees (a hairline well below the
         crown, where a strand pointing up under a load beyond Euler's would buckle), lengths 6..14 cm.

Usage:
  make_scenes.py patch --out patch_100.json
  make_scenes.py head --strands 10000 --out head_10000.json
Only the standard library; the output is one JSON line per strand.
"""
import argparse
import json
import math
import random

SCALP_RADIUS = 8.0  # cm
HAIR = {"young_modulus": 3.89e10, "poisson_ratio": 0.25, "radius": 0.005}  # dyn/cm^2, -, cm
WEIGHT_PER_LENGTH = 1.3 * math.pi * HAIR["radius"] ** 2 * 981.0  # dyn/cm


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def strand(theta, phi, length):
    """The problem of a strand clamped at polar angle theta, azimuth phi (radians)."""
    n = [math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)]
    d1 = unit(cross([0.0, 0.0, 1.0], n))
    d2 = cross(n, d1)
    load = 3.0 * WEIGHT_PER_LENGTH * length / 8.0
    r = lambda v: [c + 0.0 for c in v]  # noqa: E731 (every digit: the frame stays orthonormal to 1e-15; no -0)
    return {
        "rod": {"length": round(length, 6)},
        "left": {"position": r([SCALP_RADIUS * c for c in n]), "d1": r(d1), "d2": r(d2)},
        "right": {"force": [0, 0, -round(load, 9)]},
    }


def patch(count, rng):
    side = max(1, int(round(math.sqrt(count))))
    rods = []
    for i in range(side):
        for j in range(side):
            theta = math.radians(60 + 25 * (i + 0.5) / side)
            phi = math.radians(-15 + 30 * (j + 0.5) / side)
            rods.append(strand(theta, phi, rng.uniform(8.0, 12.0)))
    return rods


def head(count, rng):
    # Fibonacci lattice on the band of cos(theta) in [cos 115, cos 35]: even area per strand.
    lo, hi = math.cos(math.radians(115)), math.cos(math.radians(35))
    golden = math.pi * (3.0 - math.sqrt(5.0))
    rods = []
    for k in range(count):
        z = hi - (hi - lo) * (k + 0.5) / count
        rods.append(strand(math.acos(z), (golden * k) % (2 * math.pi), rng.uniform(6.0, 14.0)))
    return rods


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("layout", choices=["patch", "head"])
    parser.add_argument("--strands", type=int, default=None, help="patch: 100 (a square); head: 10000")
    parser.add_argument("--samples", type=int, default=None, help="centreline intervals per strand")
    parser.add_argument("--frames", action="store_true", help="also write the directors d1, d2, d3")
    parser.add_argument("--seed", type=int, default=9)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    count = args.strands or (100 if args.layout == "patch" else 10000)
    rods = patch(count, rng) if args.layout == "patch" else head(count, rng)
    samples = args.samples or (32 if args.layout == "patch" else 16)
    defaults = {
        "kind": "clamped-loaded",
        "rod": dict(HAIR),
        "right": {"moment": [0, 0, 0]},
        "solver": {"stages": ["simplex", "ceres"], "tolerance": 1e-10},
    }
    with open(args.out, "w") as out:
        out.write('{"kind": "scene",\n "defaults": %s,\n "output": %s,\n "rods": [\n'
                  % (json.dumps(defaults), json.dumps({"samples": samples, "frames": args.frames})))
        out.write(",\n".join("  " + json.dumps(rod) for rod in rods))
        out.write("\n ]}\n")


if __name__ == "__main__":
    main()
