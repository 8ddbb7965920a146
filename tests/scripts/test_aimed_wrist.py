#!/usr/bin/env python3
"""scripts/aimed_wrist.py (the log's aimed-wrist check): on trial files simulated here, the
orientation it writes is what its docstring says (checked from the rows: without error the
tool axis is the normalised blend of straight down and the direction to the goal; with error
the axis is off that aim by about ERR_DEG, RMS), positions, goals and objects are copied, the
same seed writes the same bytes, an existing set is kept without --force, and intentguide reads
the axis as written (the angle rule nearly always right when the wrist aims without error).
Usage: test_aimed_wrist.py INTENTGUIDE SOURCE_DIR"""
import csv
import filecmp
import json
import math
import os
import subprocess
import sys
import tempfile

bin_, root = sys.argv[1], sys.argv[2]
script = os.path.join(root, "scripts", "aimed_wrist.py")


def fail(msg):
    sys.exit(f"FAIL: {msg}")


def run(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(ln for ln in f if not ln.startswith("#")))


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def axis(row):  # third column of the rotation matrix of (qx, qy, qz, qw)
    x, y, z, w = (float(row[k]) for k in ("ee_qx", "ee_qy", "ee_qz", "ee_qw"))
    return unit([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


def aim(row, lead):
    p = [float(row[f"ee_{a}"]) for a in "xyz"]
    g = int(row["goal"])
    o = [float(row[f"obj{g}_{a}"]) for a in "xyz"]
    d = unit([o[i] - p[i] for i in range(3)])
    down = [0.0, 0.0, -1.0]
    return unit([down[i] + lead * (d[i] - down[i]) for i in range(3)])


def angle_deg(a, b):
    return math.degrees(math.acos(max(-1.0, min(1.0, sum(x * y for x, y in zip(a, b))))))


with tempfile.TemporaryDirectory() as tmp:
    src = os.path.join(tmp, "src")
    sim = subprocess.run([bin_, "simulate", "--family", "minjerk", "--trials", "6", "--seed", "3", "--out", src, "--sensor-rate",
                          "50", "--position-noise", "0.001", "--position-only", "--family-objects", "4", "4", "--change-of-mind",
                          "0", "--moving", "0", "--no-progress"], capture_output=True, text=True)
    if sim.returncode != 0:
        fail(f"simulate: {sim.stderr}")
    names = sorted(n for n in os.listdir(src) if n.endswith(".csv"))
    for lead in (1.0, 0.6):
        out = os.path.join(tmp, f"exact_{lead}")
        r = run(src, out, "0", str(lead))
        if r.returncode != 0:
            fail(f"err 0, lead {lead}: {r.stderr}")
        for name in names:
            a, b = rows(os.path.join(src, name)), rows(os.path.join(out, name))
            if len(a) != len(b):
                fail(f"{name}: {len(b)} rows written for {len(a)}")
            for ra, rb in zip(a, b):
                for k in ra:
                    if k in rb and ra[k] != rb[k]:
                        fail(f"{name}: column {k} changed ({ra[k]} -> {rb[k]})")
                x, y, z, w = (float(rb[k]) for k in ("ee_qx", "ee_qy", "ee_qz", "ee_qw"))
                if abs(x * x + y * y + z * z + w * w - 1) > 1e-5:
                    fail(f"{name}: quaternion not unit")
                off = angle_deg(axis(rb), aim(rb, lead))
                if off > 0.01:
                    fail(f"{name} t={rb['t']}: axis {off:.4f}° off the blend of down and the goal (lead {lead})")
    noisy = os.path.join(tmp, "e15")
    if run(src, noisy, "15", "1").returncode != 0:
        fail("err 15")
    offs = [angle_deg(axis(r), aim(r, 1.0)) for n in names for r in rows(os.path.join(noisy, n))]
    rms = math.sqrt(sum(o * o for o in offs) / len(offs))
    if not 7.0 < rms < 22.0:
        fail(f"err 15: the axis is {rms:.1f}° off its aim, RMS; want about 15")
    again = os.path.join(tmp, "e15b")
    run(src, again, "15", "1")
    if any(not filecmp.cmp(os.path.join(noisy, n), os.path.join(again, n), shallow=False) for n in names):
        fail("the same seed wrote different files")
    other = os.path.join(tmp, "e15c")
    run(src, other, "15", "1", "--seed", "2")
    if all(filecmp.cmp(os.path.join(noisy, n), os.path.join(other, n), shallow=False) for n in names):
        fail("--seed 2 wrote the same files as seed 1")
    before = open(os.path.join(noisy, names[0])).read()
    kept = run(src, noisy, "5", "1")
    if kept.returncode == 0 or "refusing to overwrite" not in kept.stderr:
        fail(f"overwrote without --force: {kept.returncode} {kept.stderr}")
    if open(os.path.join(noisy, names[0])).read() != before:
        fail("an existing set was changed without --force")
    if run(src, os.path.join(tmp, "bad"), "15", "0").returncode == 0:
        fail("LEAD 0 accepted")
    ev = subprocess.run([bin_, "evaluate", "--trials", os.path.join(tmp, "exact_1.0"), "--method", "angle", "--json"],
                        capture_output=True, text=True)
    if ev.returncode != 0:
        fail(f"evaluate: {ev.stderr}")
    tpr = json.loads(ev.stdout)["results"][0]["tpr_pooled"]
    if tpr < 0.95:
        fail(f"the angle rule on a wrist aimed at the goal without error: {tpr:.3f}, want >= 0.95")
print("ok")
