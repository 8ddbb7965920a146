#!/usr/bin/env bash
# The leave-one-family-out harness over several seeds, and one table of what holds across them:
#   bash scripts/generalization_seeds.sh [--force] [--trials N] OUT [SEED ...]   (seeds 1 … 8)
# Each seed's report goes to OUT/seed_K/ (`intentguide experiment generalization --seed K
# --trials N --no-shipped-lstm`, N 60 unless given); OUT/seeds.md (also printed) has, per
# held-out suite, fusion's pooled TPR averaged over the seeds, the baseline with the
# highest such mean (nearest, closing speed, MaxEnt, Javdani, HMM, heading, Robot Trajectron where
# built with LibTorch), fusion on the oriented
# trials against the angle rule, and fusion's goal switches per trial without a change of mind.
# The differences come with a 95 % interval: each seed's paired bootstrap over its trials
# (summary.json, `fusion_minus`), combined over the seeds as independent normal errors.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN:-build/bin/intentguide}
force=() trials=60
while [[ ${1:-} == --* ]]; do
  case $1 in
    --force) force=(--force); shift ;;
    --trials) trials=$2; shift 2 ;;
    *) echo "$0: unknown option $1" >&2; exit 2 ;;
  esac
done
(($# > 0)) || { echo "usage: $0 [--force] [--trials N] OUT [SEED ...]" >&2; exit 2; }
out=$1
shift
seeds=("$@")
((${#seeds[@]})) || seeds=(1 2 3 4 5 6 7 8)
if [[ -e $out/seeds.md && ${#force[@]} == 0 ]]; then
  echo "$out/seeds.md: already there; refusing to overwrite (use --force)" >&2
  exit 1
fi
mkdir -p "$out"
for s in "${seeds[@]}"; do
  echo "seed $s: $bin experiment generalization --seed $s --trials $trials --out $out/seed_$s" >&2
  "$bin" experiment generalization --seed "$s" --trials "$trials" --no-shipped-lstm --out "$out/seed_$s" "${force[@]}" > /dev/null
done
python3 - "$out" "$trials" "${seeds[@]}" > "$out/seeds.md.tmp" << 'PY'
import json, sys

out, trials, seeds = sys.argv[1], sys.argv[2], sys.argv[3:]
baselines = ("bayes", "javdani", "hmm", "closing", "nearest", "heading", "trajectron")  # trajectron: LibTorch builds
names = {"bayes": "MaxEnt", "javdani": "Javdani", "hmm": "HMM", "closing": "closing", "nearest": "nearest", "heading": "heading",
         "trajectron": "Robot Trajectron"}
suites = {}  # suite -> method -> [TPR per seed]
for s in seeds:
    summary = json.load(open(f"{out}/seed_{s}/summary.json"))
    for fold in summary["folds"]:
        for suite in fold["suites"]:
            key = f"{fold['held_out']}/{suite['suite']}"
            cell = suites.setdefault(key, {})
            for r in suite["results"]:
                cell.setdefault(r["method"], []).append(r["tpr_pooled"])
                if "fusion_minus" in r:  # (reports written before the intervals have none)
                    lo, hi = r["fusion_minus"]["ci95"]
                    cell.setdefault(r["method"] + " se", []).append((hi - lo) / (2 * 1.96))
                if r["method"] == "fusion":
                    cell.setdefault("steady", []).append(r["switches_per_steady_trial"])
mean = lambda v: sum(v) / len(v)


def interval(cell, m, gap):
    # 95 % interval of the mean over seeds of fusion − m (points), or "" without per-seed intervals
    se = cell.get(m + " se", [])
    if len(se) != len(seeds):
        return "", 0
    half = 100 * 1.96 * sum(x * x for x in se) ** 0.5 / len(se)
    return f" [{gap - half:+.1f}, {gap + half:+.1f}]", (1 if gap - half > 0 else -1 if gap + half < 0 else 0)


print(f"Seeds {' '.join(seeds)}, {trials} trials per suite (`scripts/generalization_seeds.sh`): pooled TPR [%] on each "
      "held-out family, averaged over the seeds.\n")
print("| held-out suite | fusion | best baseline | fusion − it [95 % CI] | fusion/oriented − angle [95 % CI] | steady switches |")
print("|---|---|---|---|---|---|")
ahead = beyond = behind = 0
for key, cell in suites.items():
    best = max((m for m in baselines if m in cell), key=lambda m: mean(cell[m]))  # (older reports lack javdani)
    gap = 100 * (mean(cell["fusion"]) - mean(cell[best]))
    ci, sign = interval(cell, best, gap)
    angle_gap = 100 * (mean(cell["fusion/oriented"]) - mean(cell["angle"]))
    ahead += gap >= 0
    beyond += sign > 0
    behind += sign < 0
    print(f"| {key} | {100 * mean(cell['fusion']):.1f} | {names[best]} {100 * mean(cell[best]):.1f} | {gap:+.1f}{ci} | "
          f"{angle_gap:+.1f}{interval(cell, 'angle', angle_gap)[0]} | {mean(cell['steady']):.2f} |")
print(f"\nfusion at or above every baseline on {ahead} of {len(suites)} suites (ahead of the best one beyond its "
      f"95 % interval on {beyond}, behind it beyond the interval on {behind}); mean fusion TPR "
      f"{100 * mean([mean(c['fusion']) for c in suites.values()]):.2f} %.")
PY
mv "$out/seeds.md.tmp" "$out/seeds.md"
cat "$out/seeds.md"
