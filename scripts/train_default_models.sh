#!/usr/bin/env bash
# Reproduces the shipped models in models/ from the simulator alone (seeded):
#   bash scripts/train_default_models.sh [BUILD_DIR]
# Training data: simulated trials of every scene and both operator profiles, seeds
# 1000-1999 (evaluation suites use other seeds). Diversity of styles matters more than size.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/bin/intentguide
data=$(mktemp -d /tmp/intentguide-train-XXXX)
trap 'rm -rf "$data"' EXIT
seed=1000
for scene in training random objects3 objects7 dynamic; do
  for op in expert novice; do
    n=24
    [[ $scene == training || $scene == random ]] && n=48
    "$bin" simulate --scene "$scene" --operator "$op" --trials "$n" --seed "$seed" --out "$data/${scene}_${op}" --threads 2 --no-progress
    seed=$((seed + 1))
  done
done
"$bin" train --data "$data" --window 40 --stride 4 --epochs ${EPOCHS:-25} --seed 1 --feature-mode ee_axis --out models/intent_ee_axis.igm --force
"$bin" train --data "$data" --window 40 --stride 4 --epochs ${EPOCHS:-25} --seed 1 --feature-mode heading --out models/intent_heading.igm --force
