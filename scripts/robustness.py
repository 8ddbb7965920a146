#!/usr/bin/env python3
"""Where fusion's lead holds and where it does not: one clean suite per operator family, then
the same trials seen through conditions a real recording may differ in, every method scored.

    python3 scripts/robustness.py OUT [--seeds 19 23] [--trials 60] [--families minjerk ofc ...]

Each family (sim/families.hpp) gives static 4-object trials at 50 Hz with 1 mm of position noise
and nothing else (`intentguide simulate --family F --sensor-rate 50 --position-noise 0.001`),
and at 10 and 200 Hz. The conditions are applied to those trial files, never to the simulator:
  - position only: the orientation columns dropped (what the real recordings have);
  - camera frame: position only, every position in a camera's axes (x right, y down, z forward)
    instead of the table's (z up), shifted;
  - tool L: the recorded EE point L metres back along the tool axis from where the hand ends
    (a flange logged instead of the fingertips), orientation kept;
  - above L: position only, every object's centre L metres lower (the hand ends L above what
    perception calls the object's centre: a tall object's centroid, a grasp from above).
OUT/robustness.md gets one table per condition (pooled TPR [%] of fusion, of the best simple
baseline, and their difference) and OUT/robustness.json every method's TPR per suite and seed.
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

FAMILIES = ["minjerk", "ofc", "viapoint", "hesitant", "teleop", "joystick"]
BASELINES = ["bayes", "javdani", "hmm", "closing", "nearest", "heading", "angle"]
# The Robot Trajectron-style peer, its shipped model (trained on the UR5 simulator and five of these
# families, other seeds: not held out); a column of its own, not one of the simple baselines.
PEERS = ["trajectron"]
NAMES = {"trajectron": "Robot Trajectron", "bayes": "MaxEnt", "javdani": "Javdani", "hmm": "HMM", "closing": "closing", "nearest": "nearest", "heading": "heading", "angle": "angle"}


def read_trial(path):
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    rows = list(csv.reader(ln for ln in lines if not ln.startswith("#")))
    return comments, rows[0], rows[1:]


def write_trial(path, comments, header, rows):
    with open(path, "w", newline="") as f:
        for c in comments:
            f.write(c + "\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def position_columns(header):
    """(x, y, z) column triples: the EE's and each object's."""
    ix = {h: i for i, h in enumerate(header)}
    triples = [(ix["ee_x"], ix["ee_y"], ix["ee_z"])]
    k = 0
    while f"obj{k}_x" in ix:
        triples.append((ix[f"obj{k}_x"], ix[f"obj{k}_y"], ix[f"obj{k}_z"]))
        k += 1
    return triples


def drop_orientation(header, rows):
    keep = [i for i, h in enumerate(header) if not h.startswith("ee_q")]
    return [header[i] for i in keep], [[r[i] for i in keep] for r in rows]


def transform(condition, amount, header, rows):
    """The trial as `condition` sees it (header, rows)."""
    if condition in ("position only", "camera frame", "above"):
        header, rows = drop_orientation(header, rows)
    if condition == "position only":
        return header, rows
    ix = {h: i for i, h in enumerate(header)}
    triples = position_columns(header)
    out = []
    for r in rows:
        r = list(r)
        if condition == "camera frame":
            for i, j, k in triples:
                if r[i] == "":
                    continue
                x, y, z = float(r[i]), float(r[j]), float(r[k])
                r[i], r[j], r[k] = f"{y:.6f}", f"{1.0 - z:.6f}", f"{x + 0.5:.6f}"
        elif condition == "tool":
            qx, qy, qz, qw = (float(r[ix[c]]) for c in ("ee_qx", "ee_qy", "ee_qz", "ee_qw"))
            axis = (2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy))  # tool z
            i, j, k = triples[0]
            for c, a in zip((i, j, k), axis):
                r[c] = f"{float(r[c]) - amount * a:.6f}"
        elif condition == "above":
            for _, _, k in triples[1:]:
                if r[k] != "":
                    r[k] = f"{float(r[k]) - amount:.6f}"
        out.append(r)
    return header, out


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: {p.stderr.strip()}")
    return p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--seeds", type=int, nargs="+", default=[19, 23])
    ap.add_argument("--trials", type=int, default=60)
    ap.add_argument("--families", nargs="+", default=FAMILIES, choices=FAMILIES)
    ap.add_argument("--bin", default=os.environ.get("BIN", "build/bin/intentguide"))
    ap.add_argument("--force", action="store_true", help="replace OUT/robustness.md and simulate the suites again")
    a = ap.parse_args()
    if os.path.exists(os.path.join(a.out, "robustness.md")) and not a.force:
        sys.exit(f"{a.out}/robustness.md: already there; refusing to overwrite (use --force)")
    conditions = [("clean", 0.0), ("rate 10 Hz", 0.0), ("rate 200 Hz", 0.0), ("position only", 0.0), ("camera frame", 0.0),
                  ("tool", 0.1), ("tool", 0.2), ("above", 0.1), ("above", 0.2)]
    label = lambda c, v: f"{c} {v:g} m" if v else c
    trials_dir = os.path.join(a.out, "trials")
    jobs = []  # (suite dir, family, seed, condition label)
    for seed in a.seeds:
        for fam in a.families:
            for rate in (50, 10, 200):
                d = os.path.join(trials_dir, f"{fam}_s{seed}_{rate}hz")
                if a.force or not os.path.isdir(d) or len(os.listdir(d)) != a.trials:
                    run([a.bin, "simulate", "--family", fam, "--family-objects", "4", "4", "--change-of-mind", "0", "--moving",
                         "0", "--sensor-rate", str(rate), "--position-noise", "0.001", "--trials", str(a.trials), "--seed",
                         str(seed), "--out", d, "--force", "--no-progress"])
            base = os.path.join(trials_dir, f"{fam}_s{seed}_50hz")
            jobs.append((base, fam, seed, "clean"))
            jobs.append((os.path.join(trials_dir, f"{fam}_s{seed}_10hz"), fam, seed, "rate 10 Hz"))
            jobs.append((os.path.join(trials_dir, f"{fam}_s{seed}_200hz"), fam, seed, "rate 200 Hz"))
            for cond, amount in conditions[3:]:
                name = label(cond, amount).replace(" ", "_")
                d = os.path.join(trials_dir, f"{fam}_s{seed}_{name}")
                shutil.rmtree(d, ignore_errors=True)
                os.makedirs(d)
                for f in sorted(os.listdir(base)):
                    comments, header, rows = read_trial(os.path.join(base, f))
                    header, rows = transform(cond, amount, header, rows)
                    write_trial(os.path.join(d, f), comments + [f"# robustness.py: {label(cond, amount)}"], header, rows)
                jobs.append((d, fam, seed, label(cond, amount)))

    def score(job_method):
        (d, fam, seed, cond), m = job_method
        js = json.loads(run([a.bin, "evaluate", "--trials", d, "--method", m, "--json"]))
        return (fam, seed, cond, m, js["results"][0]["tpr_pooled"], js["results"][0]["switches_per_steady_trial"])

    work = [(j, m) for j in jobs for m in ["fusion"] + BASELINES + PEERS]
    results = []
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for i, r in enumerate(pool.map(score, work)):
            results.append(r)
            print(f"\r{i + 1}/{len(work)} scored", end="", file=sys.stderr)
    print(file=sys.stderr)
    table = {}  # (cond, fam) -> method -> [TPR per seed]
    for fam, seed, cond, m, tpr, _ in results:
        table.setdefault((cond, fam), {}).setdefault(m, []).append(tpr)
    mean = lambda v: sum(v) / len(v)
    md = [f"Static 4-object trials of each operator family, {a.trials} per suite, seeds {' '.join(map(str, a.seeds))} "
          "(`python3 scripts/robustness.py`): pooled TPR [%] averaged over the seeds. Best: the simple baseline "
          "(MaxEnt, HMM, closing speed, nearest, heading, EE-axis angle) with the highest mean on that suite. Robot "
          "Trajectron: the peer's shipped model (`models/trajectron.igm`), trained on five of these families (other seeds), "
          "so not held out.\n"]
    summary = []
    for cond, amount in conditions:
        c = label(cond, amount)
        md.append(f"### {c}\n\n| family | fusion | best baseline | fusion − best | fusion steady switches | Robot Trajectron |\n"
                  "|---|---|---|---|---|---|")
        gaps = []
        for fam in a.families:
            cell = table[(c, fam)]
            fus = 100 * mean(cell["fusion"])
            best = max((m for m in BASELINES if m in cell), key=lambda m: mean(cell[m]))
            b = 100 * mean(cell[best])
            sw = mean([r[5] for r in results if r[0] == fam and r[2] == c and r[3] == "fusion"])
            gaps.append(fus - b)
            peer = f"{100 * mean(cell['trajectron']):.1f}" if "trajectron" in cell else "-"
            md.append(f"| {fam} | {fus:.1f} | {NAMES[best]} {b:.1f} | {fus - b:+.1f} | {sw:.2f} | {peer} |")
        ahead = sum(g >= 0 for g in gaps)
        summary.append(f"| {c} | {ahead} of {len(gaps)} | {min(gaps):+.1f} |")
        md.append("")
    md.insert(1, "| condition | fusion ≥ best baseline | worst gap [points] |\n|---|---|---|\n" + "\n".join(summary) + "\n")
    with open(os.path.join(a.out, "robustness.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    with open(os.path.join(a.out, "robustness.json"), "w") as f:
        json.dump([dict(zip(("family", "seed", "condition", "method", "tpr_pooled", "switches_per_steady_trial"), r))
                   for r in results], f, indent=1)
    print("\n".join(md))


if __name__ == "__main__":
    main()
