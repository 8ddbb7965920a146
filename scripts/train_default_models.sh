#!/usr/bin/env bash
# Reproduces the shipped models in models/ (seeded):
#   bash scripts/train_default_models.sh [BUILD_DIR]
# Training data (domain randomisation): simulated trials of every UR5-simulator scene and both
# operator profiles, seeds 1000-1009, and the first five operator families of sim/families.hpp
# (not joystick, added later) under randomised sensor conditions (20-200 Hz, noise, drift,
# jitter, drops, perception flicker, 30 % position only), seeds 1100-1104; evaluation suites use
# other seeds. Objective: softmax
# across the candidates (it beat independent sigmoids on held-out families: docs/results/generalization).
# Position-only trials go to the heading model only. The Robot Trajectron-style baseline
# (models/trajectron.igm, `intent.method: trajectron`) is trained on every one of these trials.
# ONLY=trajectron trains that model alone (on the same data).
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
seed=1100
for family in minjerk ofc viapoint hesitant teleop; do
  "$bin" simulate --family "$family" --trials 24 --seed "$seed" --out "$data/family_$family"
  seed=$((seed + 1))
done
if [[ ${ONLY:-} != trajectron ]]; then
  common=(--data "$data" --window 40 --stride 6 --epochs "${EPOCHS:-12}" --seed 1 --objective softmax --force)
  "$bin" train "${common[@]}" --feature-mode ee_axis --out models/intent_ee_axis.igm
  "$bin" train "${common[@]}" --feature-mode heading --out models/intent_heading.igm
fi
"$bin" train --trajectron --data "$data" --seed 1 --force --out models/trajectron.igm
