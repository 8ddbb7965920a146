#!/usr/bin/env python3
"""Trial files whose wrist aims at the goal, written from any set of trial files.

    python3 scripts/aimed_wrist.py SRC DST ERR_DEG LEAD [--seed S] [--force]

A wrist model none of our operator families has: from the first row on, the EE's tool axis
(+z of its orientation) points from the hand toward the row's goal, turned only the fraction
LEAD of the way from straight down (LEAD 1: at the goal; 0.6: between the floor below the hand
and the goal), plus an aiming error that wanders: a 3-vector added to the axis before it is
normalised, each component an Ornstein-Uhlenbeck process with a 0.5 s time constant and a
standard deviation of ERR_DEG / sqrt(2) degrees (so the axis is about ERR_DEG off its aim, RMS).
Rows with goal -1 aim at object 0. Positions, goals, objects and metadata are copied; the
orientation columns are written (replaced where SRC has them). An operator who points the tool
at what they want, as the issue's independent simulator seems to (its smallest-axis-angle rule
was its best simple method on three suites), and the case `evaluate --method angle` is made for.

Score with `intentguide evaluate --trials DST --method fusion,angle,...`. Pure Python (no
numpy): the same SRC, arguments and seed write the same bytes. DST must not hold trial files
unless --force.
"""
import math
import os
import random
import sys

TAU_S = 0.5  # s, time constant of the aiming error


def normalised(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def quaternion_taking_z_to(z):
    """(qx, qy, qz, qw) of the shortest rotation taking +z to the unit vector z."""
    c = z[2]
    if c < -0.999999:
        return (1.0, 0.0, 0.0, 0.0)  # straight down: half a turn about x
    s = math.sqrt(2.0 * (1.0 + c))
    return (-z[1] / s, z[0] / s, 0.0, s / 2.0)  # axis +z × z = (−z_y, z_x, 0)


def rewrite(src, dst, err_deg, lead, rng):
    with open(src) as f:
        lines = f.read().splitlines()
    first = next(i for i, ln in enumerate(lines) if not ln.startswith("#"))
    header = lines[first].split(",")
    col = {h.strip(): i for i, h in enumerate(header)}
    for need in ("t", "ee_x", "ee_y", "ee_z", "goal", "obj0_x"):
        if need not in col:
            sys.exit(f"{src}:{first + 1}: column '{need}' missing from the header")
    n = 0
    while f"obj{n}_x" in col:
        n += 1
    out = [ln for ln in lines[:first] if not ln.lstrip("#").strip().startswith("wrist:")]
    out.append(f"# wrist: aimed (scripts/aimed_wrist.py, error {err_deg:g} deg RMS, lead {lead:g})")
    out.append(",".join(["t", "ee_x", "ee_y", "ee_z", "ee_qx", "ee_qy", "ee_qz", "ee_qw", "goal"] +
                        [f"obj{k}_{a}" for k in range(n) for a in "xyz"]))
    sigma = math.radians(err_deg) / math.sqrt(2.0)
    e = [rng.gauss(0.0, sigma) for _ in range(3)]  # stationary from the first row
    t_last = None
    for lineno, ln in enumerate(lines[first + 1:], start=first + 2):
        if not ln.strip():
            continue
        c = ln.split(",")
        try:
            t = float(c[col["t"]])
            p = [float(c[col[f"ee_{a}"]]) for a in "xyz"]
            goal = int(float(c[col["goal"]]))
            objects = [[float(c[col[f"obj{k}_{a}"]]) for a in "xyz"] for k in range(n)]
        except (ValueError, IndexError) as ex:
            sys.exit(f"{src}:{lineno}: {ex}")
        if t_last is not None:
            a = min(1.0, max(t - t_last, 0.0) / TAU_S)
            e = [x - a * x + math.sqrt(a * (2.0 - a)) * sigma * rng.gauss(0.0, 1.0) for x in e]
        t_last = t
        target = objects[goal if 0 <= goal < n else 0]
        d = normalised([target[i] - p[i] for i in range(3)])
        down = [0.0, 0.0, -1.0]
        z = normalised([down[i] + lead * (d[i] - down[i]) + e[i] for i in range(3)])
        q = quaternion_taking_z_to(z)
        out.append(",".join([c[col["t"]]] + [c[col[f"ee_{a}"]] for a in "xyz"] + [f"{v:.7f}" for v in q] +
                            [c[col["goal"]]] + [c[col[f"obj{k}_{a}"]] for k in range(n) for a in "xyz"]))
    tmp = dst + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(tmp, dst)


def main(argv):
    force = "--force" in argv
    args = [a for a in argv if a != "--force"]
    seed = 1
    if "--seed" in args:
        i = args.index("--seed")
        try:
            seed = int(args[i + 1])
        except (IndexError, ValueError):
            sys.exit("aimed_wrist.py: --seed needs an integer")
        del args[i:i + 2]
    if len(args) != 4:
        sys.exit("usage: aimed_wrist.py SRC DST ERR_DEG LEAD [--seed S] [--force]")
    src, dst = args[0], args[1]
    try:
        err_deg, lead = float(args[2]), float(args[3])
    except ValueError:
        sys.exit(f"aimed_wrist.py: ERR_DEG and LEAD must be numbers (got '{args[2]}', '{args[3]}')")
    if not (0.0 <= err_deg <= 90.0 and 0.0 < lead <= 1.0):
        sys.exit(f"aimed_wrist.py: ERR_DEG must be in [0, 90] and LEAD in (0, 1] (got {err_deg}, {lead})")
    files = sorted(f for f in os.listdir(src) if f.endswith(".csv"))
    if not files:
        sys.exit(f"{src}: no .csv trial files")
    os.makedirs(dst, exist_ok=True)
    if not force and any(f.endswith(".csv") for f in os.listdir(dst)):
        sys.exit(f"{dst}: already holds trial files; refusing to overwrite (use --force)")
    for i, name in enumerate(files):
        rewrite(os.path.join(src, name), os.path.join(dst, name), err_deg, lead, random.Random(seed * 100003 + i))
    print(f"wrote {len(files)} trials to {dst}")


if __name__ == "__main__":
    main(sys.argv[1:])
