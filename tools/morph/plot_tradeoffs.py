#!/usr/bin/env python3
"""Radar chart of Sec. E.4.2's morphing trade-offs (Fig. E.5) from `swiftlet morph tradeoffs`'s
JSON: per morphology, roll and pitch angular acceleration, size along x_B and y_B (inverted) and
hover endurance (inverse hover power), each normalized to X."""
import argparse
import json
import math
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("spec")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    try:
        with open(a.spec) as f:
            spec = json.load(f)
        morphs = spec["morphologies"]
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_tradeoffs: {a.spec}: {e}", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    axes = [("alpha_x", "roll ang. acc."), ("alpha_y", "pitch ang. acc."), ("size_x", "1 / size x_B"),
            ("size_y", "1 / size y_B"), ("endurance", "hover endurance")]
    angles = [2 * math.pi * k / len(axes) for k in range(len(axes))]
    fig = plt.figure(figsize=(5.2, 5.2))
    ax = fig.add_subplot(111, polar=True)
    for m in morphs:
        vals = [m["normalized"][k] for k, _ in axes]
        ax.plot(angles + angles[:1], vals + vals[:1], "o-", label=m["name"], linewidth=1.5, markersize=3)
        ax.fill(angles + angles[:1], vals + vals[:1], alpha=0.08)
    ax.set_xticks(angles)
    ax.set_xticklabels([label for _, label in axes], fontsize=8)
    ax.set_title(f"Fig. E.5: morphologies normalized to X ({spec.get('vehicle', '')})", fontsize=10)
    ax.legend(loc="upper right", bbox_to_anchor=(1.25, 1.1), fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
