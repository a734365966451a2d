#!/usr/bin/env bash
# Re-records the replay fixtures in tests/replay/ (the PX4 "change indication" workflow): run it
# when a deliberate change to a pipeline changes its outputs, and review the diff of the
# *.expected.json files in the same commit. `tools/regen-replay-fixture.sh landing` re-records
# only that one (hover_takeoff | landing_pad_in_view).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${SWIFTLET:-build/release/bin/swiftlet}
only=${1:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

record() {  # NAME MISSION ARGS...: record, copy, replay, write the expected message counts
  local name=$1 mission=$2
  shift 2
  # The time limit ends each run (exit 1 is expected: neither lands that soon).
  "$bin" sim "$mission" "$@" --record --out "$tmp/$name" --log-level warn || [ $? -eq 1 ]
  cp "$tmp/$name/log.mcap" "tests/replay/$name.mcap"
  "$bin" replay "tests/replay/$name.mcap" --out "$tmp/$name/replay" --log-level warn
  python3 - "$tmp/$name/replay/summary.json" "tests/replay/$name.expected.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
expected = {"topics": {k: v["recorded"] for k, v in s["metrics"]["topics"].items()}}
json.dump(expected, open(sys.argv[2], "w"), indent=2)
PY
}

# 1.2 s: on the ground, EKF converging, arming and the first part of the take-off.
if [ -z "$only" ] || [ "$only" = hover_takeoff ]; then
  record hover_takeoff hover --seed 11 --set duration_s=1.2 --set hover.idle_s=0.3 --set hover.takeoff_time_s=1.5
fi
# 2.5 s of landing with the pad in view from the start: down-camera frames (/camera), the tag
# detector's detections and range samples cross the driver boundary. A half-resolution camera
# (same field of view) at 10 Hz keeps the log small: rendered frames barely compress.
if [ -z "$only" ] || [ "$only" = landing_pad_in_view ]; then
  record landing_pad_in_view landing --seed 2 --set duration_s=2.5 --set 'platform.start_W=[1.5,0,0]' \
    --set platform.start_jitter_m=0 --set platform.speed_mps=0.3 --set landing.idle_s=0.5 \
    --set vehicle.camera.width_px=376 --set vehicle.camera.height_px=240 --set vehicle.camera.cx_px=188 \
    --set vehicle.camera.cy_px=120 --set vehicle.camera.fx_px=120 --set vehicle.camera.fy_px=120 \
    --set tag_detector.decimate=1 --set landing_sim.camera_rate_hz=10
fi
ls -l tests/replay/
