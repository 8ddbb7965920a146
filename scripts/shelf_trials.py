#!/usr/bin/env python3
"""Trial files of reaches to goals at three heights (a shelf), written without our simulator.

    python3 scripts/shelf_trials.py OUT SEED TRIALS stack|staggered [--force]

An independent check of the intent methods on a layout the operator families do not make:
three objects 10-18 cm apart vertically at one spot 0.5-0.6 m in front of the base
(`staggered`: also 5-12 cm apart sideways), the hand starting 0.1-0.2 m from the base at
0.15-0.35 m height. Each reach is one minimum-jerk stroke (Flash & Hogan 1985) to 3 cm in
front of its goal (1 cm scatter) with a lateral and an upward bump that vanish at both ends,
after a rest of 0.3-0.6 s, lasting 0.8-1.4 s + 1.2 s/m; 100 Hz, 1 mm position noise, no
orientation (the trial file contract of DESIGN.md, position only). Goals cycle 0, 1, 2.
Score them with `intentguide evaluate --trials OUT --method all`. Pure Python (no numpy):
the same seed writes the same files.
"""
import math
import os
import random
import sys


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def mul(a, k):
    return [x * k for x in a]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def main(argv):
    args = [a for a in argv if a != "--force"]
    force = len(args) != len(argv)
    if len(args) != 4 or args[3] not in ("stack", "staggered"):
        sys.exit("usage: shelf_trials.py OUT SEED TRIALS stack|staggered [--force]")
    out, mode = args[0], args[3]
    try:
        seed, trials = int(args[1]), int(args[2])
    except ValueError:
        sys.exit(f"shelf_trials.py: SEED and TRIALS must be integers (got '{args[1]}', '{args[2]}')")
    if not 1 <= trials <= 10000:
        sys.exit(f"shelf_trials.py: TRIALS must be in [1, 10000] (got {trials})")
    os.makedirs(out, exist_ok=True)
    if not force and any(f.startswith("trial_") and f.endswith(".csv") for f in os.listdir(out)):
        sys.exit(f"{out}: already holds trial files; refusing to overwrite (use --force)")
    rng = random.Random(seed)
    rate = 100.0
    for i in range(trials):
        base = [0.55 + rng.uniform(-0.05, 0.05), rng.uniform(-0.1, 0.1), 0.05]
        gap = rng.uniform(0.10, 0.18)
        if mode == "stack":
            objects = [add(base, [0, 0, j * gap]) for j in range(3)]
        else:
            objects = [add(base, [0, (j - 1) * rng.uniform(0.05, 0.12), j * gap]) for j in range(3)]
        objects = [[v + rng.gauss(0, 0.005) for v in o] for o in objects]
        goal = i % 3
        start = [0.15 + rng.uniform(-0.05, 0.05), rng.uniform(-0.15, 0.15), rng.uniform(0.15, 0.35)]
        target = [v + rng.gauss(0, 0.01) for v in add(objects[goal], [-0.03, 0, 0])]
        distance = norm(sub(target, start))
        duration = rng.uniform(0.8, 1.4) + 1.2 * distance
        t0 = rng.uniform(0.3, 0.6)
        t_end = t0 + duration + rng.uniform(0.5, 1.0)
        direction = mul(sub(target, start), 1 / distance)
        side = cross(direction, [0, 0, 1.0])
        side = mul(side, 1 / (norm(side) + 1e-9))
        bump = mul(add(mul(side, rng.gauss(0, 0.06)), [0, 0, rng.gauss(0.03, 0.04)]), distance)
        path = os.path.join(out, f"trial_{i:03d}.csv")
        with open(path + ".tmp", "w") as f:
            f.write(f"# generator: scripts/shelf_trials.py {mode} seed {seed}, trial {i}\n")
            f.write("t,ee_x,ee_y,ee_z,goal," + ",".join(f"obj{k}_{a}" for k in range(3) for a in "xyz") + "\n")
            row = 0
            while row / rate < t_end:
                t = row / rate
                tau = min(max((t - t0) / duration, 0.0), 1.0)
                s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
                p = add(add(start, mul(sub(target, start), s)), mul(bump, 4 * s * (1 - s)))
                p = [v + rng.gauss(0, 0.001) for v in p]
                cells = ",".join(f"{v:.5f}" for o in objects for v in o)
                f.write(f"{t:.4f},{p[0]:.5f},{p[1]:.5f},{p[2]:.5f},{goal},{cells}\n")
                row += 1
        os.replace(path + ".tmp", path)
    print(f"wrote {trials} trials to {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
