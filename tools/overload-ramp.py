#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Overload ramp (issue 12): the event rate of a real-time dodge flight multiplied step by step
(fault.event_storm.factor) until the event detector sheds load, with Debian's cyclictest running
in the same window as the OS's own release-lateness baseline. For each step: the rate loop's
overruns and release lateness (p50/p99/max) next to cyclictest's, the packets the detector's
input queue took and dropped (counted, never hidden), the detector's per-packet time, the
events->command latency and the dodging outcome. Prints a Markdown table and writes
DIR/overload.md and DIR/overload.json.

  tools/overload-ramp.py --binary build/release/bin/swiftlet --out out/overload [--factors 1,3,10,30]
"""
import argparse
import json
import pathlib
import re
import shutil
import subprocess
import sys


def cyclictest_start(seconds):
    exe = shutil.which("cyclictest")
    if exe is None:
        return None
    # One measuring thread at SCHED_FIFO 80 where granted, 1 kHz like the rate loop, a histogram
    # in µs for the percentiles.
    cmd = [exe, "-q", "-m", "-t1", "-p80", "-i1000", f"-D{seconds}", "-h2000"]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def cyclictest_result(proc):
    if proc is None:
        return None
    out, _ = proc.communicate()
    hist = {}
    for line in out.splitlines():
        m = re.match(r"^(\d+)\s+(\d+)$", line.strip())
        if m:
            hist[int(m.group(1))] = int(m.group(2))
    total = sum(hist.values())
    if total == 0:
        return {"error": out.strip()[-200:]}
    def q(p):
        acc = 0
        for us in sorted(hist):
            acc += hist[us]
            if acc >= p * total:
                return us
        return max(hist)
    mx = re.search(r"# Max Latencies:\s+(\d+)", out)
    return {"p50": q(0.5), "p99": q(0.99), "max": int(mx.group(1)) if mx else max(hist), "samples": total}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--factors", default="1,3,10,30")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--storm-at", type=float, default=1.0)
    ap.add_argument("--storm-for", type=float, default=6.0)
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for factor in [int(f) for f in a.factors.split(",")]:
        run_dir = out / f"storm_x{factor}"
        cmd = [a.binary, "sim", "dodge", "--realtime", "--seed", str(a.seed), "--log-level", "error",
               "--out", str(run_dir)]
        if factor > 1:
            cmd += ["--set", f"fault.event_storm.at_s={a.storm_at}", "--set", f"fault.event_storm.for_s={a.storm_for}",
                    "--set", f"fault.event_storm.factor={factor}"]
        ct = cyclictest_start(int(a.storm_at + a.storm_for + 2))
        rc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
        cyc = cyclictest_result(ct)
        if rc == 2:
            sys.exit(f"overload-ramp: {' '.join(cmd)} refused its input (exit 2)")
        s = json.loads((run_dir / "summary.json").read_text())
        rl = s["tasks"]["rate_loop"]
        ev = s["event_detector"]
        inputs = [c for name, c in s["channels"].items() if name.startswith("sim_event_camera->event_detector")]
        row = {
            "factor": factor,
            "realtime_scheduling": s["realtime_scheduling"],
            "rate_loop_overruns": rl["overruns"],
            "rate_loop_missed": rl["missed"],
            "rate_loop_lateness_us": rl["lateness_us"],
            "cyclictest_us": cyc,
            "packets_in": sum(c["pushed"] for c in inputs),
            "packets_dropped": sum(c["dropped"] for c in inputs),
            "detector_process_us": ev["process_us"],
            "events_to_command_us": s["latency_us"].get("events_to_command"),
            "storm_events": (s.get("faults") or {}).get("storm_events", 0),
            "hits": s["metrics"].get("hits"),
            "dodged": s["metrics"].get("dodged"),
            "exit_code": rc,
        }
        rows.append(row)
        print(f"x{factor}: rate loop overruns {row['rate_loop_overruns']}, lateness p99 {rl['lateness_us']['p99']} us, "
              f"cyclictest p99 {cyc and cyc.get('p99')} us, packets dropped {row['packets_dropped']}/{row['packets_in']}",
              file=sys.stderr)
    lines = ["| events × | rate-loop overruns | rate-loop lateness p50 / p99 / max (µs) | cyclictest p50 / p99 / max (µs) "
             "| detector input: packets / dropped | detector per packet p99 (µs) | events→command p50 (ms) | hits / dodged |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L = r["rate_loop_lateness_us"]
        c = r["cyclictest_us"] or {}
        e2c = r["events_to_command_us"] or {}
        lines.append(f"| {r['factor']} | {r['rate_loop_overruns']} | {L['p50']:.0f} / {L['p99']:.0f} / {L['max']:.0f} | "
                     f"{c.get('p50', '–')} / {c.get('p99', '–')} / {c.get('max', '–')} | {r['packets_in']} / {r['packets_dropped']} | "
                     f"{r['detector_process_us']['p99']:.0f} | {e2c.get('p50', 0) / 1e3:.1f} | {r['hits']} / {r['dodged']} |")
    table = "\n".join(lines)
    print(table)
    (out / "overload.md").write_text(table + "\n")
    (out / "overload.json").write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
