#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Faults x missions: flies each mission once per injected fault (`fault.*`, sim/faults.hpp) in
lockstep and prints a Markdown table of the outcome, from each run's summary.json: "ok" (the
mission succeeded), "failsafe: landed" (the Failsafe overlay ended it on the ground), or the
failure, with the true touch-down speed and tilt when they tell something.

  tools/fault-matrix.py --binary build/release/bin/swiftlet --out out/fault-matrix [--seed 1]
      [--missions hover,landing] [--faults vio_loss,imu_spikes] [--at 8] [--jobs 2]
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys

# Every fault starts at 8 s of sim time (--at moves them all), when each of these missions is in the air.
FAULTS = {
    "none": "",
    "vio_jump": "--set fault.pose_jump.at_s=8 --set fault.pose_jump.for_s=100 --set fault.pose_jump.d_m=[1.5,0,0]",
    "vio_loss": "--set fault.pose_dropout.at_s=8 --set fault.pose_dropout.for_s=100",
    "vio_dropout_0.8s": "--set fault.pose_dropout.at_s=8 --set fault.pose_dropout.for_s=0.8",
    "imu_dropout_0.3s": "--set fault.imu_dropout.at_s=8 --set fault.imu_dropout.for_s=0.3",
    "imu_spikes": "--set fault.imu_spike.at_s=8 --set fault.imu_spike.for_s=6",
    "imu_bias_jump": "--set fault.imu_bias_jump.at_s=8 --set fault.imu_bias_jump.for_s=100 "
                     "--set fault.imu_bias_jump.acc_mps2=2 --set fault.imu_bias_jump.gyro_radps=0.3",
    "motor_weak_0.7": "--set fault.motor_weak.at_s=8 --set fault.motor_weak.for_s=100 --set fault.motor_weak.scale=0.7",
    "motor_saturation_0.4": "--set fault.motor_saturation.at_s=8 --set fault.motor_saturation.for_s=3 "
                            "--set fault.motor_saturation.max_frac=0.4",
    "mpc_nan": "--set fault.mpc_nan.at_s=8 --set fault.mpc_nan.for_s=0.5",
    "mpc_slow": "--set fault.mpc_slow.at_s=8 --set fault.mpc_slow.for_s=0.2 --set fault.mpc_slow.extra_ms=15",
    "camera_drop_0.5": "--set fault.camera_drop.at_s=8 --set fault.camera_drop.for_s=100 --set fault.camera_drop.frac=0.5",
    "camera_blackout_1s": "--set fault.camera_blackout.at_s=8 --set fault.camera_blackout.for_s=1",
    "event_storm_x10": "--set fault.event_storm.at_s=8 --set fault.event_storm.for_s=3 --set fault.event_storm.factor=10",
    "servo_stuck": "--set fault.servo_stuck.at_s=8 --set fault.servo_stuck.for_s=100 --set fault.servo_stuck.arm=0",
}
# Faults that act on only some missions' hardware (the rest of the row is "—").
MPC_MISSIONS = {"pampc_hover_to_hover", "pampc_circle", "pampc_darkness", "track"}
CAMERA_MISSIONS = {"gap", "landing", "fold_gap", "tour"}
APPLIES = {"mpc_nan": MPC_MISSIONS, "mpc_slow": MPC_MISSIONS,
           "camera_drop_0.5": CAMERA_MISSIONS, "camera_blackout_1s": CAMERA_MISSIONS,
           "event_storm_x10": {"dodge"}, "servo_stuck": {"fold_hover", "fold_circle", "fold_gap", "tour"}}
MISSIONS = ["hover", "fold_hover", "pampc_hover_to_hover", "landing", "dodge", "gap"]


def outcome(s):
    t = s.get("truth", {})
    fs = s.get("failsafe", {})
    speed = t.get("max_ground_speed_mps", float("nan"))
    tilt = math.degrees(t.get("max_tilt_rad", float("nan")))
    if s.get("success"):
        text = "ok"
    elif fs.get("engagements", 0) > 0:
        text = f"failsafe ({fs['cause']}): {fs['phase']}"
        reason = s.get("failure_reason") or ""
        if not reason.startswith("failsafe"):
            text += f"; {reason}"
    else:
        text = s.get("failure_reason") or "failed"
    est = s.get("estimator", {})
    extra = []
    if est.get("reinitializations"):
        extra.append(f"{est['reinitializations']} re-init")
    extra.append(f"{speed:.2f} m/s at the ground, tilt ≤ {tilt:.0f}°")
    return f"{text} ({', '.join(extra)})"


def fly(binary, out, mission, fault, seed, at_s):
    d = os.path.join(out, f"{mission}__{fault}")
    args = FAULTS[fault].replace("at_s=8", f"at_s={at_s:g}")
    cmd = [binary, "sim", mission, "--seed", str(seed), "--out", d] + args.split()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        with open(os.path.join(d, "summary.json")) as f:
            return mission, fault, outcome(json.load(f))
    except OSError:
        return mission, fault, f"exit {r.returncode}: {r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ''}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--missions", default=",".join(MISSIONS))
    ap.add_argument("--faults", default=",".join(FAULTS))
    ap.add_argument("--at", type=float, default=8.0, help="when every fault starts, s of sim time")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    missions = a.missions.split(",")
    faults = a.faults.split(",")
    for f in faults:
        if f not in FAULTS:
            sys.exit(f"fault-matrix: unknown fault {f!r} (known: {', '.join(FAULTS)})")
    os.makedirs(a.out, exist_ok=True)
    jobs = [(m, f) for f in faults for m in missions if f not in APPLIES or m in APPLIES[f]]
    cells = {}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        for m, f, text in ex.map(lambda mf: fly(a.binary, a.out, mf[0], mf[1], a.seed, a.at), jobs):
            cells[(m, f)] = text
    print("| fault | " + " | ".join(f"`{m}`" for m in missions) + " |")
    print("|---|" + "---|" * len(missions))
    for f in faults:
        print(f"| `{f}` | " + " | ".join(cells.get((m, f), "—") for m in missions) + " |")


if __name__ == "__main__":
    main()
