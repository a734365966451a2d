#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Checks plot_report.py end to end on a synthetic export (make_sample.py): all seven PNGs appear
# and hold a real plot (> 10 kB; an empty Agg figure is ~5 kB), an older trajectory.csv without the
# velocity/attitude columns still plots everything but state.png, missing optional inputs only
# skip their plots, and every bad-input case exits 2 naming the file (and line). Exits non-zero on any
# failure. PYTHON overrides the interpreter (default Debian's, as `swiftlet report` uses).
set -u
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
PY="${PYTHON:-/usr/bin/python3}"
PLOT="$HERE/plot_report.py"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
FAILS=0

fail() { echo "FAIL: $*" >&2; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }

# run NAME EXPECTED_RC STDERR_PATTERN DIR... : runs the plotter, checks the exit code and that
# stderr matches the pattern (empty pattern: no check).
run() {
  local name="$1" want="$2" pattern="$3"
  shift 3
  "$PY" "$PLOT" "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if [ "$rc" -ne "$want" ]; then
    fail "$name: exit $rc, expected $want; stderr: $(cat "$TMP/err")"
    return 1
  fi
  if [ -n "$pattern" ] && ! grep -qE "$pattern" "$TMP/err"; then
    fail "$name: stderr does not match /$pattern/: $(cat "$TMP/err")"
    return 1
  fi
  pass "$name"
}

sample() {  # sample DIR [make_sample options]
  local d="$1"
  shift
  "$PY" "$HERE/make_sample.py" "$d" "$@" >/dev/null || { fail "make_sample.py $d $*"; return 1; }
}

ALL="position path errors task_exec latency modes state"

# check_pngs DIR NAME... : each DIR/report/NAME.png exists, is a PNG holding a real plot, and is
# listed on the last run's stdout.
check_pngs() {
  local d="$1" p f
  shift
  for p in "$@"; do
    f="$d/report/$p.png"
    if [ ! -f "$f" ]; then
      fail "$p.png not written"
    elif [ "$(stat -c %s "$f")" -le 10240 ]; then
      fail "$p.png only $(stat -c %s "$f") bytes"
    elif [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' ')" != "89504e470d0a1a0a" ]; then
      fail "$p.png is not a PNG"
    elif ! grep -qF "$f" "$TMP/out"; then
      fail "$p.png not listed on stdout"
    else
      pass "$p.png ($(stat -c %s "$f") bytes)"
    fi
  done
}

# 1. Full input (a hover flight with one GapApproach → GapTraverse → Recover pass): seven plots,
#    all listed on stdout.
sample "$TMP/full"
grep -q ',GapTraverse,' "$TMP/full/report/trajectory.csv" || fail "sample has no GapTraverse rows"
if run "full sample" 0 "" "$TMP/full"; then
  check_pngs "$TMP/full" $ALL
fi

# 1b. Older export (no velocity/attitude columns): everything but state.png, with a note.
sample "$TMP/oldcsv" --old-csv
if run "old-format trajectory.csv" 0 "lacks vx_true.*skipping state.png" "$TMP/oldcsv"; then
  check_pngs "$TMP/oldcsv" position path errors modes task_exec latency
  [ ! -e "$TMP/oldcsv/report/state.png" ] || fail "old-format CSV: state.png should not exist"
fi

# 2. Failed run with a crash: still plots (titles and log error axis take other code paths).
sample "$TMP/failed" --failed
run "failed-run sample" 0 "" "$TMP/failed"

# 3. Run not recorded: trajectory plots skipped with a note, histogram plots still made.
sample "$TMP/norec" --no-trajectory
if run "no trajectory.csv" 0 "trajectory.csv.*skipping" "$TMP/norec"; then
  for p in task_exec latency; do
    [ -s "$TMP/norec/report/$p.png" ] || fail "no trajectory: $p.png missing"
  done
  for p in position path errors modes state; do
    [ ! -e "$TMP/norec/report/$p.png" ] || fail "no trajectory: $p.png should not exist"
  done
fi

# 4. Only the trajectory (no histograms.json, no summary.json): five plots.
sample "$TMP/trajonly" && rm "$TMP/trajonly/histograms.json" "$TMP/trajonly/summary.json"
if run "trajectory only" 0 "histograms.json not found" "$TMP/trajonly"; then
  [ -s "$TMP/trajonly/report/modes.png" ] || fail "trajectory only: modes.png missing"
  [ -s "$TMP/trajonly/report/state.png" ] || fail "trajectory only: state.png missing"
fi

# 4b. A run without a gap pass still gets state.png (no event lines to draw).
sample "$TMP/nogap"
sed -i 's/,\(GapApproach\|GapTraverse\|Recover\),/,Hover,/' "$TMP/nogap/report/trajectory.csv"
if run "no gap modes" 0 "" "$TMP/nogap"; then
  check_pngs "$TMP/nogap" state
fi

# 5. Exit-2 cases.
run "no arguments" 2 "usage"
run "missing DIR" 2 "no such directory" "$TMP/does-not-exist"
mkdir -p "$TMP/empty"
run "DIR without inputs" 2 "nothing to plot" "$TMP/empty"

sample "$TMP/badnum"
sed -i '5s/^\([^,]*\),[^,]*,/\1,abc,/' "$TMP/badnum/report/trajectory.csv"
run "non-numeric CSV cell" 2 "trajectory.csv:5: column x_true" "$TMP/badnum"

sample "$TMP/badfields"
sed -i '7s/,[^,]*$//' "$TMP/badfields/report/trajectory.csv"
run "CSV row with missing field" 2 "trajectory.csv:7: 22 fields, header has 23" "$TMP/badfields"

sample "$TMP/badfieldsold" --old-csv
sed -i '7s/,Idle$//' "$TMP/badfieldsold/report/trajectory.csv"
run "old-format CSV row with missing field" 2 "trajectory.csv:7: 10 fields" "$TMP/badfieldsold"

sample "$TMP/badstate"
sed -i '9s/,[^,]*$/,north/' "$TMP/badstate/report/trajectory.csv"
run "non-numeric attitude cell" 2 "trajectory.csv:9: column yaw_est_deg" "$TMP/badstate"

sample "$TMP/badheader"
sed -i '1s/z_ref/zref/' "$TMP/badheader/report/trajectory.csv"
run "CSV header lacks a column" 2 "trajectory.csv:1: .*z_ref" "$TMP/badheader"

sample "$TMP/badjson"
sed -i '3s/$/ ]]/' "$TMP/badjson/histograms.json"
run "malformed histograms.json" 2 "histograms.json:3: malformed JSON" "$TMP/badjson"

sample "$TMP/badhist"
"$PY" - "$TMP/badhist/histograms.json" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
j["latency_us"]["imu_to_motor"]["count"].append(1)
json.dump(j, open(sys.argv[1], "w"))
EOF
run "histogram with mismatched lengths" 2 "histograms.json: latency_us.imu_to_motor" "$TMP/badhist"

sample "$TMP/badsummary"
echo '{"mission": "hover",' >"$TMP/badsummary/summary.json"
run "malformed summary.json" 2 "summary.json:[0-9]+: malformed JSON" "$TMP/badsummary"

if [ "$FAILS" -ne 0 ]; then
  echo "$FAILS check(s) failed" >&2
  exit 1
fi
echo "all checks passed"
