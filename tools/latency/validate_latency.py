#!/usr/bin/env python3
"""App. C's closed-loop validation (issue 10; `make campaign-latency`, not CI).

For each (s, tau_added, u) combination, flies `swiftlet sim dodge --config config/validation/
dodge_pillar.yaml` straight at a static pillar over a sweep of speeds (fractions of the model's
v_bar) and seeds: a range oracle reports the pillar once within s, the avoidance sees it tau later
and side-steps with the bang-bang of (C.6) at u over r = r_o + r_v. Per combination it prints the
measured boundary — the midpoint between the fastest speed below which every run avoided and the
next swept speed — against the model's v_bar (C.9) with tau as flown (the scorer's median
`reaction_s`: the added latency plus the graph's own), writes CAMPAIGN_DIR/validation.json and
plots success against speed with v_bar drawn in (--plot). Exit 1 if a boundary is more than
--tolerance from v_bar.

  tools/latency/validate_latency.py --combo 4,0.2,10 --combo 6,0.3,10 --combo 4,0.1,5 \
      --plot docs/figures/latency_validation.png
"""
import argparse
import concurrent.futures
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from campaign import run_one  # noqa: E402  (tools/campaign.py: one `swiftlet sim` run)


def v_bar(s, tau, r, u):
    """(C.9): v_bar = s / (tau + 2 sqrt(r / u))."""
    return s / (tau + 2.0 * math.sqrt(r / u))


def boundary(speeds, success):
    """Midpoint between the fastest speed up to which every run avoided and the next one."""
    ok = [all(success[v]) for v in speeds]
    k = 0
    while k < len(speeds) and ok[k]:
        k += 1
    if k == 0:
        return speeds[0] / 2.0, "below the sweep"
    if k == len(speeds):
        return speeds[-1], "above the sweep"
    return 0.5 * (speeds[k - 1] + speeds[k]), ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--combo", action="append", default=[], help="s,tau_added,u (m, s, m/s^2); repeatable")
    ap.add_argument("--fractions", default="0.70,0.75,0.80,0.85,0.90,0.95,1.00,1.05,1.10,1.15,1.20,1.25,1.30",
                    help="speeds swept, as fractions of the model's v_bar for tau_added")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--radius", type=float, default=0.5, help="r = r_o + r_v of the config, m")
    ap.add_argument("--binary", default="build/release/bin/swiftlet")
    ap.add_argument("--config", default="config/validation/dodge_pillar.yaml")
    ap.add_argument("--out", default="out/campaign-latency")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--tolerance", type=float, default=0.10)
    ap.add_argument("--plot", default="", help="PNG of success against speed with v_bar drawn in")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for every run; repeatable")
    ap.add_argument("--replot", default="", help="only redraw --plot from this validation.json")
    args = ap.parse_args()
    if args.replot:
        with open(args.replot) as f:
            plot(json.load(f)["combinations"], args.plot)
        return 0
    combos = [tuple(float(x) for x in c.split(",")) for c in args.combo] or [(4.0, 0.2, 10.0), (6.0, 0.3, 10.0),
                                                                            (4.0, 0.1, 5.0)]
    fractions = [float(f) for f in args.fractions.split(",")]
    jobs = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for ci, (s, tau, u) in enumerate(combos):
            nominal = v_bar(s, tau, args.radius, u)
            for f in fractions:
                v = round(f * nominal, 3)
                sets = args.set + [f"pillar.range_m={s}", f"perception.added_latency_s={tau}", f"avoidance.evade.accel_mps2={u}",
                        f"dodge.speed_mps={v}"]
                for seed in range(1, args.seeds + 1):
                    out = os.path.join(args.out, f"c{ci}_v{v:.3f}_s{seed}")
                    jobs.append((ci, v, seed, pool.submit(run_one, args.binary, "dodge", seed, sets, out, args.config)))
        results = [(ci, v, seed, fut.result()) for ci, v, seed, fut in jobs]

    report = []
    ok = True
    print(f"{'s m':>5s} {'tau+ s':>7s} {'u m/s2':>7s} {'tau s':>7s} {'v_bar':>7s} {'boundary':>9s} {'ratio':>6s}")
    for ci, (s, tau, u) in enumerate(combos):
        runs = [(v, r) for c, v, _, r in results if c == ci]
        speeds = sorted({v for v, _ in runs})
        success = {v: [r["success"] for vv, r in runs if vv == v] for v in speeds}
        reactions = [r["metrics"]["reaction_s"] for _, r in runs if r["metrics"].get("reaction_s", -1) > 0]
        tau_flown = statistics.median(reactions) if reactions else tau
        model = v_bar(s, tau_flown, args.radius, u)
        measured, note = boundary(speeds, success)
        ratio = measured / model
        within = abs(ratio - 1.0) <= args.tolerance and not note
        ok = ok and within
        speed_at_range = {v: statistics.mean(r["metrics"]["speed_at_range_mps"] for vv, r in runs if vv == v)
                          for v in speeds}
        report.append({"range_m": s, "added_latency_s": tau, "accel_mps2": u, "radius_m": args.radius,
                       "tau_flown_s": tau_flown, "v_bar_mps": model, "boundary_mps": measured, "ratio": ratio,
                       "within_tolerance": within, "note": note,
                       "speeds": [{"speed_mps": v, "speed_at_range_mps": speed_at_range[v],
                                   "success": sum(success[v]) / len(success[v])} for v in speeds]})
        print(f"{s:5.1f} {tau:7.3f} {u:7.1f} {tau_flown:7.3f} {model:7.2f} {measured:9.2f} {ratio:6.3f}"
              f"{'' if within else '  OUTSIDE ' + format(args.tolerance, '.0%')} {note}")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "validation.json"), "w") as f:
        json.dump({"combinations": report, "seeds": args.seeds, "tolerance": args.tolerance}, f, indent=2)
    if args.plot:
        plot(report, args.plot)
    return 0 if ok else 1


def plot(report, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = min(4, len(report))
    rows = (len(report) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.3 * rows), squeeze=False)
    for ax in axes.flat[len(report):]:
        ax.axis("off")
    for ax, c in zip(axes.flat, report):
        v = [p["speed_mps"] for p in c["speeds"]]
        ax.plot(v, [p["success"] for p in c["speeds"]], "o-", label="measured (avoided fraction)")
        ax.axvline(c["v_bar_mps"], color="C3", linestyle="--", label=f"model v̄ = {c['v_bar_mps']:.2f} m/s")
        ax.axvline(c["boundary_mps"], color="C2", linestyle=":", label=f"measured boundary {c['boundary_mps']:.2f}")
        ax.set_title(f"s = {c['range_m']:g} m, τ = {c['tau_flown_s'] * 1e3:.0f} ms, ū = {c['accel_mps2']:g} m/s²",
                     fontsize=9)
        ax.set_xlabel("speed toward the obstacle, m/s")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower left")
    for row in axes:
        row[0].set_ylabel("runs that avoided the pillar")
    fig.suptitle("App. C closed-loop validation: a static pillar, range oracle + added latency, bang-bang side-step",
                 fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    sys.exit(main())
