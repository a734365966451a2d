#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Writes a plausible `swiftlet report DIR` export (report/trajectory.csv, histograms.json,
# summary.json) from a synthetic hover flight, so plot_report.py can be tested and eyeballed
# without building or flying the C++ stack. Deterministic (fixed seed).
# Usage: make_sample.py DIR [--no-trajectory] [--failed]
import argparse
import json
import math
import os
import random

# Mirrors core/histogram.cpp (16 sub-buckets per power of two, values in ns) so the sample's
# bucket edges look exactly like the real export, including the zero bucket.
_SUB_BITS = 4
_SUB = 1 << _SUB_BITS


def _bucket_of(v_ns):
    if v_ns < _SUB:
        return max(v_ns, 0)
    msb = v_ns.bit_length() - 1
    octave = msb - _SUB_BITS + 1
    sub = (v_ns >> (msb - _SUB_BITS)) & (_SUB - 1)
    return octave * _SUB + sub


def _bucket_upper(b):
    if b < _SUB:
        return b
    octave, sub = divmod(b, _SUB)
    return ((_SUB + sub + 1) << (octave - 1)) - 1


def _histogram(values_us):
    counts = {}
    for v in values_us:
        b = _bucket_of(int(round(v * 1000.0)))
        counts[b] = counts.get(b, 0) + 1
    if not counts:
        return {"upper_us": [], "count": [], "p50": 0, "p99": 0, "max": 0}, 0
    buckets = sorted(counts)
    total = sum(counts.values())
    vmax = max(values_us)

    def quantile(q):
        seen = 0
        for b in buckets:
            seen += counts[b]
            if seen >= q * total:
                return min(_bucket_upper(b) / 1000.0, vmax)
        return vmax

    h = {"upper_us": [_bucket_upper(b) / 1000.0 for b in buckets],
         "count": [counts[b] for b in buckets],
         "p50": quantile(0.5), "p99": quantile(0.99), "max": vmax}
    return h, total


def _min_jerk(a, b, s):
    s = min(max(s, 0.0), 1.0)
    return a + (b - a) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def _trajectory(rng, failed):
    # Hover mission timeline (config/missions/hover.yaml), with a non-zero waypoint offset so the
    # path views have something to show.
    t_takeoff, t_transfer, t_hover, t_land, t_landed, t_end = 1.0, 4.0, 7.0, 17.0, 20.0, 21.0
    h = 1.5
    wp = (1.0, 0.5, 2.0)
    if failed:
        t_end = 12.0
    rows = []
    err = [0.0, 0.0, 0.0]
    n = int(t_end * 100) + 1
    for i in range(n):
        t = i / 100.0
        if t < t_takeoff:
            mode, ref = "Idle", None
        elif t < t_transfer:
            mode = "Takeoff"
            ref = (0.0, 0.0, _min_jerk(0.0, h, (t - t_takeoff) / (t_transfer - t_takeoff)))
        elif t < t_hover:
            mode = "Hover"
            s = (t - t_transfer) / (t_hover - t_transfer)
            ref = (_min_jerk(0.0, wp[0], s), _min_jerk(0.0, wp[1], s), _min_jerk(h, wp[2], s))
        elif t < t_land:
            mode, ref = "Hover", wp
        elif t < t_landed:
            mode = "Land"
            ref = (wp[0], wp[1], _min_jerk(wp[2], 0.0, (t - t_land) / (t_landed - t_land)))
        else:
            mode, ref = "Landed", (wp[0], wp[1], 0.0)
        # Tracking error: a slowly wandering first-order disturbance, larger while moving.
        moving = mode in ("Takeoff", "Land") or (mode == "Hover" and t < t_hover)
        for k in range(3):
            err[k] = 0.98 * err[k] + rng.gauss(0.0, 0.004 if moving else 0.0015)
        if ref is None:
            true = (0.0, 0.0, 0.0)
        else:
            true = tuple(max(ref[k] + err[k], 0.0) if k == 2 else ref[k] + err[k] for k in range(3))
        if failed and t > 10.0:
            # Drift off and drop, as a crash would look.
            true = (true[0] + 0.8 * (t - 10.0) ** 2, true[1], max(true[2] - 1.2 * (t - 10.0) ** 2, 0.0))
        est = None if t < 0.2 else tuple(true[k] + rng.gauss(0.0, 0.006) for k in range(3))
        rows.append((t, true, est, ref, mode))
    return rows


def _fmt(v):
    return "" if v is None else f"{v:.5f}"


def main():
    ap = argparse.ArgumentParser(description="Write a synthetic swiftlet report input DIR.")
    ap.add_argument("dir")
    ap.add_argument("--no-trajectory", action="store_true", help="omit report/trajectory.csv (run not recorded)")
    ap.add_argument("--failed", action="store_true", help="simulate a crashed run")
    args = ap.parse_args()
    rng = random.Random(1)
    os.makedirs(os.path.join(args.dir, "report"), exist_ok=True)

    rows = _trajectory(rng, args.failed)
    if not args.no_trajectory:
        with open(os.path.join(args.dir, "report", "trajectory.csv"), "w") as f:
            f.write("t_s,x_true,y_true,z_true,x_est,y_est,z_est,x_ref,y_ref,z_ref,mode\n")
            for t, true, est, ref, mode in rows:
                cells = [f"{t:.3f}"] + [_fmt(v) for v in true]
                cells += [_fmt(None if est is None else v) for v in (est or (None,) * 3)]
                cells += [_fmt(None if ref is None else v) for v in (ref or (None,) * 3)]
                f.write(",".join(cells + [mode]) + "\n")

    sim_time_s = rows[-1][0]
    # Per-task CPU time per step: a log-normal body with a rare slow tail (cache misses,
    # preemption), scaled to each task's work.
    tasks = {"sensor_io": (1000, 80, 0.15), "rate_loop": (1000, 90, 0.25), "ekf": (4000, 70, 6.0),
             "controller": (10000, 60, 2.0), "mission": (20000, 50, 0.8), "scorer": (10000, 10, 0.3)}
    hist = {"tasks": {}, "latency_us": {}}
    summary_tasks = {}
    for name, (period_us, prio, median_us) in tasks.items():
        runs = int(sim_time_s * 1e6 / period_us)
        exec_us = [median_us * math.exp(rng.gauss(0.0, 0.25)) * (8.0 if rng.random() < 0.005 else 1.0)
                   for _ in range(runs)]
        h_exec, _ = _histogram(exec_us)
        h_late, _ = _histogram([0.0] * runs)  # lockstep: lateness is always zero
        hist["tasks"][name] = {"exec_us": h_exec, "lateness_us": h_late}
        summary_tasks[name] = {"period_us": period_us, "priority": prio, "runs": runs, "overruns": 0, "missed": 0,
                               "exec_us": {"count": runs, **{k: h_exec[k] for k in ("p50", "p99", "max")}},
                               "lateness_us": {"count": runs, "p50": 0, "p99": 0, "max": 0}}
    n_rate = summary_tasks["rate_loop"]["runs"]
    h_lat, _ = _histogram([0.45 * math.exp(rng.gauss(0.0, 0.3)) + (12.0 if rng.random() < 0.002 else 0.0)
                           for _ in range(n_rate)])
    hist["latency_us"]["imu_to_motor"] = h_lat
    h_pose, _ = _histogram([8.0 * math.exp(rng.gauss(0.0, 0.2)) for _ in range(int(sim_time_s * 30))])
    hist["latency_us"]["pose_to_estimate"] = h_pose
    hist["latency_us"]["unused"] = {"upper_us": [], "count": [], "p50": 0, "p99": 0, "max": 0}
    with open(os.path.join(args.dir, "histograms.json"), "w") as f:
        json.dump(hist, f, indent=1)

    summary = {"schema": "swiftlet.summary/1", "mission": "hover", "seed": 1, "success": not args.failed,
               "failure_reason": "crashed at t=11.4 s" if args.failed else None, "sim_time_s": sim_time_s,
               "wall_time_s": 1.4, "realtime_factor": sim_time_s / 1.4, "runtime": "lockstep",
               "realtime_scheduling": False,
               "metrics": {"pos_err_rms_m": 0.014, "pos_err_max_m": 0.025, "hover_samples": 10000,
                           "landed": not args.failed, "crashed": args.failed},
               "tasks": summary_tasks,
               "latency_us": {k: {"count": sum(v["count"]), "p50": v["p50"], "p99": v["p99"], "max": v["max"]}
                              for k, v in hist["latency_us"].items()},
               "channels": {"imu->ekf": {"pushed": n_rate, "dropped": 0}}}
    with open(os.path.join(args.dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(args.dir)


if __name__ == "__main__":
    main()
