#!/usr/bin/env python3
"""Issue 09's fold_hover sweep (Table E.1; not CI; `make campaign-fold`).

Runs `swiftlet sim fold_hover` for seeds 1..N (60 s in each of X, T, H, O and one random
morphology per seed), in parallel, and prints per morphology the mean over seeds of the mean
absolute position error per axis and of its standard deviation, beside Table E.1. Writes
OUT/fold_hover.json. Exit 1 if a run fails or a mean exceeds Table E.1's (random: the worst of
the thesis' X, T, H rows).
"""
import argparse
import concurrent.futures
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from campaign import run_one  # noqa: E402

TABLE_E1 = {"X": [0.022, 0.014, 0.024], "T": [0.029, 0.026, 0.031], "H": [0.035, 0.022, 0.029],
            "O": [0.084, 0.127, 0.119], "random": [0.035, 0.026, 0.031]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--binary", default="build/release/bin/swiftlet")
    ap.add_argument("--out", default="out/campaign-fold")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--set", action="append", default=[], help="key=value passed to every run; repeatable")
    a = ap.parse_args()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futs = {s: pool.submit(run_one, a.binary, "fold_hover", s, a.set, os.path.join(a.out, f"s{s}"))
                for s in range(1, a.seeds + 1)}
        runs = {s: f.result() for s, f in futs.items()}
    ok = all(r["success"] for r in runs.values())
    for s, r in runs.items():
        if not r["success"]:
            print(f"seed {s}: {r['failure_reason']}")
    names = runs[1]["metrics"]["morphologies"]
    table = {}
    print(f"{'morphology':12s} {'mean |e| x/y/z (m)':>26s} {'std x/y/z (m)':>26s} {'Table E.1 mean':>24s}")
    for n in names:
        means = [r["metrics"]["pos_err_mean_m"][n] for r in runs.values() if r["success"]]
        stds = [r["metrics"]["pos_err_std_m"][n] for r in runs.values() if r["success"]]
        if not means:
            continue
        mu = [sum(m[i] for m in means) / len(means) for i in range(3)]
        sd = [sum(m[i] for m in stds) / len(stds) for i in range(3)]
        worst = [max(m[i] for m in means) for i in range(3)]
        ref = TABLE_E1.get(n.split("#")[0])
        table[n] = {"mean_m": mu, "std_m": sd, "worst_seed_mean_m": worst, "table_e1_mean_m": ref}
        if ref is not None:
            ok = ok and all(mu[i] <= ref[i] for i in range(3))
        fmt = lambda v: "/".join(f"{x:.3f}" for x in v)  # noqa: E731
        print(f"{n:12s} {fmt(mu):>26s} {fmt(sd):>26s} {fmt(ref) if ref else '-':>24s}")
    steps = [r["metrics"]["morph_steps"] for r in runs.values()]
    overruns = [r["tasks"]["rate_loop"]["overruns"] for r in runs.values()]
    trans = [r["metrics"]["transition_max_err_m"] for r in runs.values()]
    print(f"transition steps per run {min(steps)}-{max(steps)}, rate-loop overruns {sum(overruns)}, "
          f"largest error while folding {max(trans):.3f} m, success {sum(r['success'] for r in runs.values())}/{len(runs)}")
    ok = ok and sum(overruns) == 0
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "fold_hover.json"), "w") as f:
        json.dump({"seeds": a.seeds, "sets": a.set, "table": table, "overruns": sum(overruns),
                   "transition_max_err_m": max(trans)}, f, indent=2)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
