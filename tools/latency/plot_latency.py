#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Draws one figure of the perception-latency model (App. C: Fig. C.3, C.4, C.5 or C.10) from what
# `swiftlet latency plot FIG --out PNG` computed: SPEC.json (titles, axis labels and limits,
# shaded spans, panels and their series) and the CSV it names (series,x,y), both beside the PNG.
# The C++ side does every computation; this only draws. Standard library + matplotlib (Agg) only,
# because it runs under Debian's /usr/bin/python3 without a virtualenv.
# Exit codes: 0 written, 1 matplotlib missing, 2 usage or a malformed input (the message names the
# file and line).
import argparse
import csv
import json
import math
import os
import sys

PROG = "plot_latency"
DPI = 110


class InputError(Exception):
    """A malformed input; the message names the file (and line where there is one)."""


def read_spec(path):
    try:
        with open(path, encoding="utf-8") as f:
            spec = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: line {e.lineno}: {e.msg}")
    for key in ("figure", "title", "x_label", "y_label", "csv", "panels"):
        if key not in spec:
            raise InputError(f"{path}: missing '{key}'")
    if not spec["panels"] or any("series" not in p for p in spec["panels"]):
        raise InputError(f"{path}: 'panels' must be a non-empty list of {{title, series}}")
    return spec


def read_curves(path):
    curves = {}
    try:
        with open(path, encoding="utf-8", newline="") as f:
            rows = csv.reader(f)
            header = next(rows, None)
            if header != ["series", "x", "y"]:
                raise InputError(f"{path}: line 1: expected the header series,x,y")
            for n, row in enumerate(rows, start=2):
                if len(row) != 3:
                    raise InputError(f"{path}: line {n}: expected 3 fields, got {len(row)}")
                try:
                    x, y = float(row[1]), float(row[2])
                except ValueError:
                    raise InputError(f"{path}: line {n}: not a number")
                curves.setdefault(row[0], ([], []))
                curves[row[0]][0].append(x)
                curves[row[0]][1].append(y)
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}")
    return curves


def draw(spec, curves, out):
    import matplotlib

    matplotlib.use("Agg")  # headless: called from the C++ CLI, often over ssh or in CI
    import matplotlib.pyplot as plt

    panels = spec["panels"]
    fig, axes = plt.subplots(1, len(panels), figsize=(max(8.0, 5.2 * len(panels)), 4.6), sharey=True, squeeze=False)
    for ax, panel in zip(axes[0], panels):
        for s in panel["series"]:
            if s["id"] not in curves:
                raise InputError(f"{spec['csv']}: no rows for series '{s['id']}'")
            xs, ys = curves[s["id"]]
            # Infinite values (a zero-latency, infinitely agile corner) are left out of the line.
            pts = [(x, y) for x, y in zip(xs, ys) if math.isfinite(y)]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], label=s["label"], linewidth=1.6)
        for y in spec.get("hlines", []):
            ax.axhline(y, color="0.3", linewidth=0.8)
        if "shade_below" in spec:
            lo = spec.get("y_lim", [None, None])[0]
            ax.axhspan(lo if lo is not None else -1e3, spec["shade_below"], color="0.9", zorder=0)
        for i, span in enumerate(spec.get("vspans", [])):
            ax.axvspan(span["from"], span["to"], color=f"C{7 + i}", alpha=0.18, label=span["label"], zorder=0)
        if spec.get("y_log"):
            ax.set_yscale("log")
        if spec.get("x_lim"):
            ax.set_xlim(*spec["x_lim"])
        if spec.get("y_lim"):
            ax.set_ylim(*spec["y_lim"])
        if panel.get("title"):
            ax.set_title(panel["title"], fontsize=10)
        ax.set_xlabel(spec["x_label"])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel(spec["y_label"])
    fig.suptitle(spec["title"], fontsize=11)
    if spec.get("caption"):
        fig.text(0.5, 0.01, spec["caption"], ha="center", fontsize=8, color="0.3")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__)
    ap.add_argument("spec", help="the figure's JSON, as swiftlet latency plot writes it")
    ap.add_argument("--out", required=True, help="the PNG to write")
    args = ap.parse_args()
    try:
        spec = read_spec(args.spec)
        curves = read_curves(os.path.join(os.path.dirname(os.path.abspath(args.spec)), spec["csv"]))
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print(f"{PROG}: matplotlib is not installed for {sys.executable} (Debian: python3-matplotlib)",
              file=sys.stderr)
        return 1
    try:
        draw(spec, curves, args.out)
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
