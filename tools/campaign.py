#!/usr/bin/env python3
"""Monte-Carlo campaign over seeds and --set variations (not CI; `make campaign`).

Runs `swiftlet sim MISSION` for every combination, in parallel (one job per core), and prints a
table of success rate and the mean of the chosen metrics per combination; writes CAMPAIGN_DIR/
campaign.json. Exit 1 if any combination is below --min-success.

  tools/campaign.py gap --seeds 20 --vary "gap.roll_deg=0,gap.pitch_deg=0" \
      --vary "gap.roll_deg=20,gap.pitch_deg=0" --metrics pos_err_at_gap_m,vel_err_at_gap_mps
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys


def run_one(binary, mission, seed, sets, out, config=None):
    """One `swiftlet sim` run; its summary.json (exit 2 or no summary ends the campaign)."""
    cmd = [binary, "sim", mission, "--seed", str(seed), "--out", out, "--log-level", "warn"]
    if config:
        cmd += ["--config", config]
    for s in sets:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    path = os.path.join(out, "summary.json")
    if proc.returncode == 2 or not os.path.exists(path):
        raise SystemExit(f"campaign: {' '.join(cmd)} failed with exit {proc.returncode}:\n{proc.stderr}")
    with open(path) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mission")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--vary", action="append", default=[], help="comma-separated key=value sets; repeatable")
    ap.add_argument("--metrics", default="", help="comma-separated metric names to average")
    ap.add_argument("--binary", default="build/release/bin/swiftlet")
    ap.add_argument("--out", default="out/campaign")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--min-success", type=float, default=0.0)
    ap.add_argument("--config", default=None, help="mission file instead of config/missions/MISSION.yaml")
    args = ap.parse_args()
    combos = [[s for s in v.split(",") if s] for v in args.vary] or [[]]
    metrics = [m for m in args.metrics.split(",") if m]
    jobs = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for ci, sets in enumerate(combos):
            for seed in range(1, args.seeds + 1):
                out = os.path.join(args.out, f"c{ci}_s{seed}")
                jobs.append((ci, seed, pool.submit(run_one, args.binary, args.mission, seed, sets, out, args.config)))
        results = [(ci, seed, fut.result()) for ci, seed, fut in jobs]
    table = []
    ok = True
    print(f"{'variation':40s} {'success':>9s} " + " ".join(f"{m:>22s}" for m in metrics))
    for ci, sets in enumerate(combos):
        runs = [r for c, _, r in results if c == ci]
        succ = sum(1 for r in runs if r["success"]) / len(runs)
        means = {}
        for m in metrics:
            vals = [r["metrics"].get(m) for r in runs if isinstance(r["metrics"].get(m), (int, float))]
            means[m] = sum(vals) / len(vals) if vals else None
        failures = sorted({r["failure_reason"] for r in runs if not r["success"]})
        table.append({"sets": sets, "runs": len(runs), "success_rate": succ, "means": means, "failures": failures})
        ok = ok and succ >= args.min_success
        cells = " ".join(f"{means[m]:22.4f}" if means[m] is not None else f"{'-':>22s}" for m in metrics)
        print(f"{' '.join(sets) or '(defaults)':40s} {100 * succ:8.1f}% {cells}")
        for fr in failures:
            print(f"    failure: {fr}")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "campaign.json"), "w") as f:
        json.dump({"mission": args.mission, "seeds": args.seeds, "table": table}, f, indent=2)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
