#!/usr/bin/env bash
# intentguide_ros2_node --sim, heard by a peer that knows only ROS 2's names (ros2_force_listener).
# usage: test_sim_peer.sh NODE LISTENER
set -euo pipefail
node=$1 listener=$2
export ROS_DOMAIN_ID=$(( 20 + $$ % 60 ))
log=$(mktemp)
"$node" --sim --ros-args -p intent.method:=fusion -p duration:=9 >"$log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -f "$log"' EXIT
sleep 1
if ! "$listener" 6 800; then
  echo "FAILED: the peer did not receive WrenchStamped at >= 800 Hz with a non-zero force"; cat "$log"; exit 1
fi
wait $pid
grep -q 'sim: trial 0' "$log" || { echo "FAILED: no simulated trial ended"; cat "$log"; exit 1; }
grep 'force: ' "$log"
