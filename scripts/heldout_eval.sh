#!/usr/bin/env bash
# Held-out comparison of intent models and every baseline on ten simulated suites (five scenes x
# expert/novice, 20 trials each, seeds 9000-9009: never training seeds), as a markdown table:
#   bash scripts/heldout_eval.sh [--trials N] MODEL.igm [MODEL.igm ...]
# Cells are TPR pooled (rows from the model's warm-up / first full window on).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BIN:-build/bin/intentguide}
trials=20
if [[ ${1:-} == --trials ]]; then trials=$2; shift 2; fi
(($# > 0)) || { echo "usage: $0 [--trials N] MODEL.igm [MODEL.igm ...]" >&2; exit 2; }
data=$(mktemp -d /tmp/intentguide-heldout-XXXX)
trap 'rm -rf "$data"' EXIT
tpr() { "$bin" evaluate --json "$@" | python3 -c 'import json,sys; print("%.1f" % (100 * json.load(sys.stdin)["results"][0]["tpr_pooled"]))'; }
header="| suite |"
rule="|---|"
for m in "$@"; do header+=" $(basename "$m") |"; rule+="---|"; done
for b in bayes hmm closing nearest; do header+=" $b |"; rule+="---|"; done
echo "$header"
echo "$rule"
seed=9000
for scene in training random objects3 objects7 dynamic; do
  for op in expert novice; do
    dir="$data/${scene}_${op}"
    "$bin" simulate --scene "$scene" --operator "$op" --trials "$trials" --seed "$seed" --out "$dir" --no-progress > /dev/null
    row="| $scene $op |"
    for m in "$@"; do row+=" $(tpr --trials "$dir" --model "$m" --method lstm) |"; done
    for b in bayes hmm closing nearest; do row+=" $(tpr --trials "$dir" --method "$b") |"; done
    echo "$row"
    seed=$((seed + 1))
  done
done
