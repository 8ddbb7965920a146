#!/usr/bin/env python3
"""scripts/robustness.py: each condition's trial files are the clean ones transformed as its
docstring says (checked row by row here, not by the script's own code), the table's fusion
cells are what `intentguide evaluate` gives on those files, and an existing report is kept
without --force.  Usage: test_robustness.py INTENTGUIDE SOURCE_DIR"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

bin_, root = sys.argv[1], sys.argv[2]
script = os.path.join(root, "scripts", "robustness.py")


def rows(path):
    with open(path, newline="") as f:
        r = list(csv.DictReader(ln for ln in f if not ln.startswith("#")))
    return r


def fail(msg):
    sys.exit(f"FAIL: {msg}")


with tempfile.TemporaryDirectory() as work:
    out = os.path.join(work, "out")
    cmd = [sys.executable, script, out, "--trials", "3", "--families", "minjerk", "--seeds", "19", "--bin", bin_]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"robustness.py failed: {p.stderr}")
    trials = os.path.join(out, "trials")
    clean = rows(os.path.join(trials, "minjerk_s19_50hz", "trial_000.csv"))
    # position only: the same positions, no orientation column
    po = rows(os.path.join(trials, "minjerk_s19_position_only", "trial_000.csv"))
    if any(k.startswith("ee_q") for k in po[0]) or len(po) != len(clean):
        fail("position-only suite keeps orientation columns or loses rows")
    if po[5]["ee_x"] != clean[5]["ee_x"] or po[5]["obj2_z"] != clean[5]["obj2_z"]:
        fail("position-only suite changed a position")
    # camera frame: (x, y, z) -> (y, 1 - z, x + 0.5), pairwise distances kept
    cam = rows(os.path.join(trials, "minjerk_s19_camera_frame", "trial_000.csv"))
    for key in ("ee", "obj0", "obj3"):
        x, y, z = (float(clean[7][f"{key}_{c}"]) for c in "xyz")
        got = tuple(float(cam[7][f"{key}_{c}"]) for c in "xyz")
        if max(abs(a - b) for a, b in zip(got, (y, 1 - z, x + 0.5))) > 2e-6:
            fail(f"camera frame: {key} {got}, want {(y, 1 - z, x + 0.5)}")
    # tool 0.1 m: the EE point 0.1 m from the clean one, objects unchanged, orientation kept
    tool = rows(os.path.join(trials, "minjerk_s19_tool_0.1_m", "trial_000.csv"))
    for i in (0, len(clean) // 2, len(clean) - 1):
        d = math.dist([float(tool[i][f"ee_{c}"]) for c in "xyz"], [float(clean[i][f"ee_{c}"]) for c in "xyz"])
        if abs(d - 0.1) > 2e-5 or tool[i]["ee_qw"] != clean[i]["ee_qw"] or tool[i]["obj1_x"] != clean[i]["obj1_x"]:
            fail(f"tool 0.1 m, row {i}: EE moved {d} m")
    # the tool axis points down at the end of a reach: the recorded point lies above the hand
    if not float(tool[-1]["ee_z"]) > float(clean[-1]["ee_z"]) + 0.09:
        fail("tool 0.1 m: the recorded point is not above the hand at the end of the reach")
    # above 0.2 m: every object 0.2 m lower, the EE unchanged, no orientation
    above = rows(os.path.join(trials, "minjerk_s19_above_0.2_m", "trial_000.csv"))
    if abs(float(clean[3]["obj0_z"]) - float(above[3]["obj0_z"]) - 0.2) > 2e-6 or above[3]["ee_z"] != clean[3]["ee_z"]:
        fail("above 0.2 m: objects not lowered by 0.2 m, or the EE moved")
    # the report: nine condition tables, fusion cells equal to evaluate's pooled TPR on the same files
    md = open(os.path.join(out, "robustness.md")).read()
    if md.count("\n### ") != 9:
        fail(f"expected 9 condition tables, got {md.count(chr(10) + '### ')}")
    for cond, d in (("camera frame", "minjerk_s19_camera_frame"), ("above 0.2 m", "minjerk_s19_above_0.2_m")):
        js = json.loads(subprocess.run([bin_, "evaluate", "--trials", os.path.join(trials, d), "--method", "fusion", "--json"],
                                       capture_output=True, text=True, check=True).stdout)
        want = 100 * js["results"][0]["tpr_pooled"]
        section = md.split(f"### {cond}\n")[1]
        row = next(ln for ln in section.splitlines() if ln.startswith("| minjerk |"))
        got = float(row.split("|")[2])
        if abs(got - want) > 0.051:
            fail(f"{cond}: table says fusion {got}, evaluate gives {want:.2f}")
    rec = json.load(open(os.path.join(out, "robustness.json")))
    if len(rec) != 9 * 9:
        fail(f"robustness.json: {len(rec)} records, want 81 (9 conditions x 9 methods: fusion, 7 baselines, the peer)")
    # the peer's column: the shipped Robot Trajectron-style model, as evaluate scores it
    js = json.loads(subprocess.run([bin_, "evaluate", "--trials", os.path.join(trials, "minjerk_s19_position_only"), "--method",
                                    "trajectron", "--json"], capture_output=True, text=True, check=True).stdout)
    row = next(ln for ln in md.split("### position only\n")[1].splitlines() if ln.startswith("| minjerk |"))
    if abs(float(row.split("|")[6]) - 100 * js["results"][0]["tpr_pooled"]) > 0.051:
        fail(f"position only: the Robot Trajectron column says {row.split('|')[6]}, evaluate gives "
             f"{100 * js['results'][0]['tpr_pooled']:.2f}")
    before = md
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 0 or "refusing to overwrite" not in p.stderr + p.stdout:
        fail("an existing report was overwritten without --force")
    if open(os.path.join(out, "robustness.md")).read() != before:
        fail("robustness.md changed")
print("ok: transforms as documented, fusion cells match evaluate, existing report kept")
