#!/usr/bin/env bash
# Re-records the replay fixture in tests/replay/ (the PX4 "change indication" workflow): run it
# when a deliberate change to a pipeline changes its outputs, and review the diff of
# hover_takeoff.expected.json in the same commit.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${SWIFTLET:-build/release/bin/swiftlet}
tmp=$(mktemp -d)
# 1.2 s: on the ground, EKF converging, arming and the first part of the take-off. The time
# limit ends the run (exit 1 is expected: the mission does not land in 1.2 s).
"$bin" sim hover --seed 11 --set duration_s=1.2 --set hover.idle_s=0.3 --set hover.takeoff_time_s=1.5 \
  --record --out "$tmp" --log-level warn || [ $? -eq 1 ]
cp "$tmp/log.mcap" tests/replay/hover_takeoff.mcap
"$bin" replay tests/replay/hover_takeoff.mcap --out "$tmp/replay" --log-level warn
python3 - "$tmp/replay/summary.json" tests/replay/hover_takeoff.expected.json <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
expected = {"topics": {k: v["recorded"] for k, v in s["metrics"]["topics"].items()}}
json.dump(expected, open(sys.argv[2], "w"), indent=2)
PY
rm -rf "$tmp"
ls -l tests/replay/
