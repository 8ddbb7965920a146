#!/usr/bin/env python3
"""scripts/shelf_trials.py (the README's goals at three heights): the files are what its
docstring says (checked here from the rows, not by the script's code), the same seed writes the
same bytes, an existing set is kept without --force, and on the README's seeds (stack 5,
staggered 6, 60 trials) fusion is at or above MaxEnt, closing speed, nearest and heading, not
behind the HMM beyond the paired interval, with at most 3 goal switches per trial.
Usage: test_shelf_trials.py INTENTGUIDE SOURCE_DIR"""
import csv
import filecmp
import json
import math
import os
import subprocess
import sys
import tempfile

bin_, root = sys.argv[1], sys.argv[2]
script = os.path.join(root, "scripts", "shelf_trials.py")


def fail(msg):
    sys.exit(f"FAIL: {msg}")


def write(out, seed, trials, mode, *extra):
    return subprocess.run([sys.executable, script, out, str(seed), str(trials), mode, *extra], capture_output=True, text=True)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(ln for ln in f if not ln.startswith("#")))


def xyz(row, key):
    return [float(row[f"{key}_{c}"]) for c in "xyz"]


def check_files(out, mode, trials):
    names = sorted(n for n in os.listdir(out) if n.endswith(".csv"))
    if names != [f"trial_{i:03d}.csv" for i in range(trials)]:
        fail(f"{mode}: files {names[:3]}..., want trial_000.csv ... trial_{trials - 1:03d}.csv")
    for i, name in enumerate(names):
        r = rows(os.path.join(out, name))
        if any(k.startswith("ee_q") for k in r[0]) or "obj3_x" in r[0]:
            fail(f"{mode}/{name}: not position only with three objects: {list(r[0])}")
        if any(abs(float(b["t"]) - float(a["t"]) - 0.01) > 1e-6 for a, b in zip(r, r[1:])):
            fail(f"{mode}/{name}: not 100 Hz")
        if {row["goal"] for row in r} != {str(i % 3)}:
            fail(f"{mode}/{name}: goal {set(row['goal'] for row in r)}, want {i % 3} throughout")
        o = [xyz(r[0], f"obj{k}") for k in range(3)]
        for k in (1, 2):  # each level 10-18 cm above the one below (5 mm of scatter per axis)
            rise = o[k][2] - o[k - 1][2]
            side = abs(o[k][1] - o[k - 1][1])
            if not 0.08 < rise < 0.20:
                fail(f"{mode}/{name}: level {k} {rise:.3f} m above the one below")
            if mode == "stack" and side > 0.025:
                fail(f"{mode}/{name}: stacked levels {side:.3f} m apart sideways")
            if mode == "staggered" and not 0.03 < side < 0.14:
                fail(f"{mode}/{name}: staggered levels {side:.3f} m apart sideways")
        if not all(0.45 < v[0] < 0.67 for v in o):
            fail(f"{mode}/{name}: objects not 0.5-0.6 m in front of the base: {o}")
        start, end = xyz(r[0], "ee"), xyz(r[-1], "ee")
        if not (0.09 < start[0] < 0.21 and 0.14 < start[2] < 0.36):
            fail(f"{mode}/{name}: start {start}")
        # the reach ends 3 cm in front of its goal (1 cm of scatter, 1 mm of noise)
        if math.dist(end, [o[i % 3][0] - 0.03, o[i % 3][1], o[i % 3][2]]) > 0.05:
            fail(f"{mode}/{name}: the reach ends {math.dist(end, o[i % 3]):.3f} m from its goal")


def evaluate(out):
    p = subprocess.run([bin_, "evaluate", "--trials", out, "--method", "fusion,bayes,hmm,closing,nearest,heading", "--json"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"evaluate failed: {p.stderr}")
    d = json.loads(p.stdout)
    return {r["method"]: r for r in d["results"]}, d["fusion_minus"]


with tempfile.TemporaryDirectory() as work:
    for mode, seed in (("stack", 5), ("staggered", 6)):
        out = os.path.join(work, mode)
        p = write(out, seed, 60, mode)
        if p.returncode != 0:
            fail(f"shelf_trials.py {mode} failed: {p.stderr}")
        check_files(out, mode, 60)
        again = os.path.join(work, mode + "_again")
        write(again, seed, 60, mode)
        if not all(filecmp.cmp(os.path.join(out, n), os.path.join(again, n), shallow=False) for n in os.listdir(out)):
            fail(f"{mode}: the same seed wrote different files")
        before = open(os.path.join(out, "trial_000.csv")).read()
        p = write(out, seed + 1, 60, mode)
        if p.returncode == 0 or "refusing to overwrite" not in p.stderr + p.stdout:
            fail(f"{mode}: an existing set was not kept without --force (rc {p.returncode})")
        if open(os.path.join(out, "trial_000.csv")).read() != before:
            fail(f"{mode}: a refused run changed trial_000.csv")
        res, minus = evaluate(out)
        fusion = res["fusion"]["tpr_pooled"]
        for m in ("bayes", "closing", "nearest", "heading"):
            if fusion < res[m]["tpr_pooled"]:
                fail(f"{mode}: fusion {fusion:.4f} below {m} {res[m]['tpr_pooled']:.4f}")
        lo, hi = minus["hmm"]["ci95"]
        if hi < 0:
            fail(f"{mode}: fusion behind the HMM beyond the interval: [{lo:+.4f}, {hi:+.4f}]")
        if res["fusion"]["switches_per_steady_trial"] > 3:
            fail(f"{mode}: {res['fusion']['switches_per_steady_trial']:.2f} goal switches per trial")
        print(f"{mode}: fusion {fusion:.4f}, MaxEnt {res['bayes']['tpr_pooled']:.4f}, HMM {res['hmm']['tpr_pooled']:.4f} "
              f"(fusion - it [{lo:+.4f}, {hi:+.4f}]), closing {res['closing']['tpr_pooled']:.4f}, "
              f"switches {res['fusion']['switches_per_steady_trial']:.2f}")
print("shelf_trials: ok")
