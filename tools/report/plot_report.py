#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Plots a `swiftlet report DIR` export as PNGs in DIR/report/: position.png, path.png,
# errors.png, modes.png, state.png (from report/trajectory.csv; state.png — estimated vs true
# position, velocity and attitude with the gap-pass events marked — needs the velocity/attitude
# columns newer exports append, and is skipped with a note for older ones) and task_exec.png,
# latency.png (from histograms.json); summary.json only feeds the titles. Standard library + matplotlib (Agg) only,
# because it runs under Debian's /usr/bin/python3 without a virtualenv.
# Exit codes: 0 plots written (missing optional inputs are skipped with a note on stderr),
# 2 missing DIR, nothing to plot, or a malformed input (message names the file and line).
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # headless: called from the C++ CLI, often over ssh or in CI
import matplotlib.lines  # noqa: E402
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

PROG = "plot_report"
TRAJ_COLUMNS = ["t_s", "x_true", "y_true", "z_true", "x_est", "y_est", "z_est", "x_ref", "y_ref", "z_ref", "mode"]
# Appended by newer exports (after mode); all of them or none feed state.png. Angles are Z-Y-X
# Euler angles of q_WB in degrees.
STATE_COLUMNS = ["vx_true", "vy_true", "vz_true", "vx_est", "vy_est", "vz_est",
                 "roll_true_deg", "pitch_true_deg", "yaw_true_deg", "roll_est_deg", "pitch_est_deg", "yaw_est_deg"]
DPI = 110
# One colour per kind of signal, the same in every figure, so a reader learns them once.
C_TRUE, C_EST, C_REF = "#1f77b4", "#ff7f0e", "#2ca02c"


class InputError(Exception):
    """A malformed input; the message already names the file (and line where there is one)."""


def note(msg):
    print(f"{PROG}: {msg}", file=sys.stderr)


# ---------------------------------------------------------------------------------------------
# Inputs


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: malformed JSON: {e.msg} (column {e.colno})") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read: {e}") from None


class Trajectory:
    """Columns of trajectory.csv as float arrays (NaN where a cell was empty) plus mode names.
    vel_*/att_* are None when the CSV predates the velocity/attitude columns; state_missing then
    names the ones it lacks."""

    def __init__(self, t, true, est, ref, mode, state=None, state_missing=()):
        self.t, self.true, self.est, self.ref, self.mode = t, true, est, ref, mode
        self.vel_true, self.vel_est, self.att_true, self.att_est = state if state is not None else (None,) * 4
        self.state_missing = list(state_missing)

    def has_state(self):
        return self.vel_true is not None

    def first_time(self, mode):
        """Time of the first row in `mode`, or None when the run never entered it."""
        i = next((i for i, m in enumerate(self.mode) if m == mode), None)
        return None if i is None else float(self.t[i])

    def time_span(self):
        """(t_first, t_last), widened when there is a single row so the axes are not singular."""
        t0, t1 = float(self.t[0]), float(self.t[-1])
        return (t0, t1) if t1 > t0 else (t0 - 0.5, t0 + 0.5)

    def segments(self):
        """Runs of constant mode as (mode, t_start, t_end); a run ends where the next begins."""
        out = []
        start = 0
        for i in range(1, len(self.mode) + 1):
            if i == len(self.mode) or self.mode[i] != self.mode[start]:
                t_end = self.t[i] if i < len(self.mode) else self.t[-1]
                out.append((self.mode[start], float(self.t[start]), float(t_end)))
                start = i
        return out


def load_trajectory(path):
    try:
        f = open(path, encoding="utf-8", newline="")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e}") from None
    with f:
        reader = csv.reader(f)
        try:
            header = next(reader, None)
            if header is None:
                raise InputError(f"{path}:1: empty file, expected header {','.join(TRAJ_COLUMNS)}")
            header = [h.strip() for h in header]
            missing = [c for c in TRAJ_COLUMNS if c not in header]
            if missing:
                raise InputError(f"{path}:1: header lacks column(s) {', '.join(missing)}; "
                                 f"expected {','.join(TRAJ_COLUMNS)}")
            state_missing = [c for c in STATE_COLUMNS if c not in header]
            has_state = not state_missing
            idx = {c: header.index(c) for c in TRAJ_COLUMNS + (STATE_COLUMNS if has_state else [])}
            numeric = TRAJ_COLUMNS[:-1] + (STATE_COLUMNS if has_state else [])
            rows, modes = [], []
            for cells in reader:
                if not cells:
                    continue  # a trailing blank line is harmless
                line = reader.line_num
                if len(cells) != len(header):
                    raise InputError(f"{path}:{line}: {len(cells)} fields, header has {len(header)}")
                vals = []
                for c in numeric:
                    s = cells[idx[c]].strip()
                    if s == "":
                        # Estimate/reference are legitimately empty before they exist; time is not.
                        if c == "t_s":
                            raise InputError(f"{path}:{line}: t_s is empty")
                        vals.append(math.nan)
                        continue
                    try:
                        vals.append(float(s))
                    except ValueError:
                        raise InputError(f"{path}:{line}: column {c}: '{s}' is not a number") from None
                rows.append(vals)
                modes.append(cells[idx["mode"]].strip() or "?")
        except (csv.Error, UnicodeDecodeError) as e:
            raise InputError(f"{path}:{reader.line_num}: {e}") from None
    if not rows:
        return None
    a = np.array(rows, dtype=float)
    state = (a[:, 10:13], a[:, 13:16], a[:, 16:19], a[:, 19:22]) if has_state else None
    return Trajectory(a[:, 0], a[:, 1:4], a[:, 4:7], a[:, 7:10], modes, state, state_missing)


def check_hist(path, where, h):
    if not isinstance(h, dict):
        raise InputError(f"{path}: {where}: expected an object with upper_us/count/p50/p99/max")
    for k in ("upper_us", "count"):
        if not isinstance(h.get(k), list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                     for v in h[k]):
            raise InputError(f"{path}: {where}.{k}: expected a list of numbers")
    if len(h["upper_us"]) != len(h["count"]):
        raise InputError(f"{path}: {where}: upper_us has {len(h['upper_us'])} entries, count {len(h['count'])}")
    for k in ("p50", "p99", "max"):
        if not isinstance(h.get(k), (int, float)) or isinstance(h.get(k), bool):
            raise InputError(f"{path}: {where}.{k}: expected a number")


def load_histograms(path):
    j = load_json(path)
    if not isinstance(j, dict):
        raise InputError(f"{path}:1: expected an object with 'tasks' and 'latency_us'")
    tasks = j.get("tasks", {})
    lat = j.get("latency_us", {})
    if not isinstance(tasks, dict) or not isinstance(lat, dict):
        raise InputError(f"{path}: 'tasks' and 'latency_us' must be objects")
    for name, t in tasks.items():
        if not isinstance(t, dict) or "exec_us" not in t:
            raise InputError(f"{path}: tasks.{name}: expected an object with exec_us")
        for k, h in t.items():
            check_hist(path, f"tasks.{name}.{k}", h)
    for name, h in lat.items():
        check_hist(path, f"latency_us.{name}", h)
    return tasks, lat


def run_title(summary):
    """'hover · seed 1 · success' (or FAILED with the reason), for every figure's suptitle."""
    if not summary:
        return "swiftlet run", "black"
    parts = [str(summary.get("mission", "?")), f"seed {summary.get('seed', '?')}"]
    ok = summary.get("success")
    if ok is True:
        parts.append("success")
    elif ok is False:
        reason = summary.get("failure_reason")
        parts.append("FAILED" + (f": {reason}" if reason else ""))
    if summary.get("runtime"):
        parts.append(str(summary["runtime"]))
    return "  ·  ".join(parts), ("black" if ok is not False else "#c00000")


# ---------------------------------------------------------------------------------------------
# Trajectory figures


def mode_colours(traj):
    # Colours by first appearance keep neighbouring modes distinct, and the same mode gets the same
    # colour in every figure of one report.
    cmap = plt.get_cmap("tab10")
    names = list(dict.fromkeys(traj.mode))
    return {m: cmap(i % 10) for i, m in enumerate(names)}


def mark_modes(ax, segs, colours, label):
    """Vertical lines at mode changes; labels (if asked) sit just above the axes in the mode's
    modes.png colour. Modes can change within a fraction of a second (Recover → Failsafe → Land),
    so each label takes the lowest row where it clears the previous label on that row."""
    t_lo, t_hi = segs[0][1], max(segs[-1][2], segs[0][1] + 1e-9)
    fig_w_pt = ax.figure.get_figwidth() * 72.0 * 0.85  # axes width before layout; close enough
    row_end = []  # per row: axes fraction where its last label ends
    for i, (m, t0, _) in enumerate(segs):
        if i > 0:
            ax.axvline(t0, color="0.55", lw=0.8, ls="--", zorder=0)
        if not label:
            continue
        x = (t0 - t_lo) / (t_hi - t_lo)
        width = (len(m) * 8 * 0.62 + 6) / fig_w_pt
        row = next((r for r, end in enumerate(row_end) if end < x), len(row_end))
        if row == len(row_end):
            row_end.append(0.0)
        row_end[row] = x + width
        ax.annotate(m, xy=(t0, 1.0), xycoords=("data", "axes fraction"), xytext=(2, 2 + 10 * row),
                    textcoords="offset points", fontsize=8, ha="left", va="bottom",
                    color=colours.get(m, "0.25"), fontweight="bold", annotation_clip=False)


def plot_position(traj, out, title):
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(11, 8), constrained_layout=True)
    segs = traj.segments()
    colours = mode_colours(traj)
    for k, (ax, axis) in enumerate(zip(axes, "xyz")):
        ax.plot(traj.t, traj.ref[:, k], color=C_REF, lw=1.6, ls="--", label="reference")
        # Estimate under the truth: the truth-vs-reference gap is what this figure is for; the
        # estimate's own error has its panel in errors.png.
        ax.plot(traj.t, traj.est[:, k], color=C_EST, lw=0.8, alpha=0.8, label="estimate")
        ax.plot(traj.t, traj.true[:, k], color=C_TRUE, lw=1.2, label="true")
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(True, alpha=0.3)
        mark_modes(ax, segs, colours, label=(k == 0))
    axes[0].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=9)
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(*traj.time_span())
    fig.suptitle(f"Position vs reference (world frame)\n{title[0]}", color=title[1])
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_path(traj, out, title):
    fig, axes = plt.subplots(1, 2, figsize=(12, 6), constrained_layout=True)
    for ax, (i, j), name in zip(axes, ((0, 1), (0, 2)), ("Top view (x–y)", "Side view (x–z)")):
        ax.plot(traj.ref[:, i], traj.ref[:, j], color=C_REF, lw=1.8, ls="--", label="reference")
        ax.plot(traj.true[:, i], traj.true[:, j], color=C_TRUE, lw=1.0, label="true")
        ax.plot(traj.true[0, i], traj.true[0, j], "o", color="k", ms=6, label="start")
        ax.plot(traj.true[-1, i], traj.true[-1, j], "x", color="#c00000", ms=9, mew=2, label="end")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]" if j == 1 else "z [m]")
        ax.set_title(name)
        # 'datalim' keeps the two panels the same size even when the flight is almost vertical,
        # which a pure equal-aspect box would squeeze to a sliver.
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize=9)
    fig.suptitle(f"Flight path: true vs reference\n{title[0]}", color=title[1])
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def rms(v):
    v = v[np.isfinite(v)]
    return math.sqrt(float(np.mean(v * v))) if v.size else math.nan


def plot_errors(traj, out, title):
    pos_err = np.linalg.norm(traj.true - traj.ref, axis=1)  # NaN where no reference yet
    est_err = np.linalg.norm(traj.est - traj.true, axis=1)
    hover = np.array([m == "Hover" for m in traj.mode])
    segs = traj.segments()
    colours = mode_colours(traj)
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(11, 6.5), constrained_layout=True)
    for ax, err, colour, what in ((axes[0], pos_err, C_TRUE, "tracking error ‖p_true − p_ref‖"),
                                  (axes[1], est_err, C_EST, "estimation error ‖p_est − p_true‖")):
        # The summary's pos_err_rms_m is over Hover only, so the legend gives both to compare.
        def cm(v):
            return "n/a" if math.isnan(v) else f"{v * 100:.2f} cm"
        label = f"{what}\nRMS {cm(rms(err))} (all)"
        if hover.any():
            label += f", {cm(rms(err[hover]))} (Hover)"
        ax.plot(traj.t, err * 100.0, color=colour, lw=1.0, label=label)
        ax.set_ylabel("error [cm]")
        finite = err[np.isfinite(err) & (err > 0)] * 100.0
        if finite.size and np.percentile(finite, 99.5) > 30 * np.median(finite):
            # A crash or divergence would flatten the normal flight to a line at zero; log keeps
            # both readable.
            ax.set_yscale("log")
            ax.set_ylim(bottom=max(np.percentile(finite, 1), 1e-3))
        else:
            ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=9)
        mark_modes(ax, segs, colours, label=(ax is axes[0]))
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(*traj.time_span())
    fig.suptitle(f"Position errors\n{title[0]}", color=title[1])
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_modes(traj, out, title):
    segs = traj.segments()
    colours = mode_colours(traj)
    names = list(colours)
    fig, ax = plt.subplots(figsize=(11, 1.2 + 0.45 * len(names)), constrained_layout=True)
    span = traj.time_span()[1] - traj.time_span()[0]
    for m, t0, t1 in segs:
        y = names.index(m)
        ax.barh(y, t1 - t0, left=t0, height=0.6, color=colours[m], edgecolor="k", lw=0.5)
        # Durations only where they fit inside the bar; short blips would be unreadable.
        if (t1 - t0) / span > 0.06:
            ax.text((t0 + t1) / 2, y, f"{t1 - t0:.1f} s", ha="center", va="center", fontsize=8)
        elif (t1 - t0) / span > 0.005 and t1 < traj.t[-1] - 0.08 * span:
            # Too short to hold its label: put it just after the bar, where the row is empty.
            ax.text(t1, y, f" {t1 - t0:.1f} s" if t1 - t0 >= 0.1 else f" {t1 - t0:.2f} s", ha="left", va="center", fontsize=8)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names)
    ax.invert_yaxis()  # first mode on top, reading order follows the flight
    ax.set_xlim(*traj.time_span())
    ax.set_xlabel("time [s]")
    ax.grid(True, axis="x", alpha=0.3)
    ax.set_title(f"Mission modes\n{title[0]}", color=title[1])
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


# Gap-pass events state.png marks: (mode whose first sample marks it, label, line style).
GAP_EVENTS = (("GapApproach", "approach", ":"), ("GapTraverse", "$t_0$, traverse", "--"), ("Recover", "recover", "-."))
C_EVENT = "0.25"


def unwrap_deg(v, like=None):
    """Angles in degrees made continuous over their finite samples (NaN gaps kept). With `like`,
    shifted by whole turns so the first sample sits nearest `like` at that time, so the estimate
    and the truth unwrap onto the same branch even when one starts later than the other."""
    out = v.copy()
    ok = np.isfinite(v)
    if not ok.any():
        return out
    out[ok] = np.degrees(np.unwrap(np.radians(v[ok])))
    if like is not None:
        i = int(np.argmax(ok))
        if np.isfinite(like[i]):
            out[ok] -= 360.0 * round((out[i] - like[i]) / 360.0)
    return out


def plot_state(traj, out, title):
    """Fig. A.6-style estimate-vs-truth overview: position, velocity and attitude, one axis per
    panel, with the gap pass's approach start, traverse start t0 and recovery start marked."""
    yaw_true = unwrap_deg(traj.att_true[:, 2])
    att_true = np.column_stack([traj.att_true[:, :2], yaw_true])
    att_est = np.column_stack([traj.att_est[:, :2], unwrap_deg(traj.att_est[:, 2], like=yaw_true)])
    rows = (("position", traj.true, traj.est, ("x", "y", "z"), "m", 100.0, "cm"),
            ("velocity", traj.vel_true, traj.vel_est, ("$v_x$", "$v_y$", "$v_z$"), "m/s", 100.0, "cm/s"),
            ("attitude", att_true, att_est, (r"roll $\phi$", r"pitch $\theta$", r"yaw $\psi$"), "°", 1.0, "°"))
    events = [(traj.first_time(m), label, ls) for m, label, ls in GAP_EVENTS]
    events = [e for e in events if e[0] is not None]
    t_traverse = traj.first_time("GapTraverse")
    t_recover = traj.first_time("Recover")

    fig = plt.figure(figsize=(14, 8.8), constrained_layout=True)
    # A thin fourth row holds the shared legend, so the layout engine makes room for it without
    # widening any one column.
    gs = fig.add_gridspec(4, 3, height_ratios=[1, 1, 1, 0.07])
    axes = np.empty((3, 3), dtype=object)
    for r in range(3):
        for k in range(3):
            axes[r, k] = fig.add_subplot(gs[r, k], sharex=axes[0, 0] if (r, k) != (0, 0) else None)
            if r < 2:
                axes[r, k].tick_params(labelbottom=False)
    for r, (what, true, est, names, unit, err_scale, err_unit) in enumerate(rows):
        for k in range(3):
            ax = axes[r, k]
            if t_traverse is not None:
                # The traverse itself (t0 until recovery begins, or the end of the run).
                ax.axvspan(t_traverse, t_recover if t_recover is not None and t_recover > t_traverse else traj.t[-1],
                           color="0.88", lw=0, zorder=0)
            for t_ev, _, ls in events:
                ax.axvline(t_ev, color=C_EVENT, lw=1.0, ls=ls, zorder=1)
            ax.plot(traj.t, true[:, k], color=C_TRUE, lw=1.3, label="ground truth", zorder=3)
            ax.plot(traj.t, est[:, k], color=C_EST, lw=1.1, ls="--", label="estimate", zorder=4)
            ax.set_ylabel(f"{names[k]} [{unit}]")
            ax.grid(True, alpha=0.3)
            e = rms(est[:, k] - true[:, k]) * err_scale
            if not math.isnan(e):
                # A handle-less legend, so 'best' keeps the number off the curves.
                leg = ax.legend([matplotlib.lines.Line2D([], [], ls="")], [f"RMS est. error {e:.2g} {err_unit}"],
                                loc="best", fontsize=8, handlelength=0, handletextpad=0, framealpha=0.8,
                                edgecolor="none", borderpad=0.3)
                leg.get_texts()[0].set_color("0.3")
    for ax in axes[0]:
        # Event labels above the top row, stacked where they would collide (t0 and recover can be
        # a fraction of a second apart in a 20 s run).
        t_lo, t_hi = traj.time_span()
        w_pt = fig.get_figwidth() * 72.0 / 3 * 0.8
        row_end = []
        for t_ev, label, _ in events:
            x = (t_ev - t_lo) / (t_hi - t_lo)
            plain = label.replace("$t_0$", "t0")
            row = next((i for i, end in enumerate(row_end) if end < x), len(row_end))
            if row == len(row_end):
                row_end.append(-1.0)
            row_end[row] = x + (len(plain) * 8 * 0.6 + 6) / w_pt
            ax.annotate(label, xy=(t_ev, 1.0), xycoords=("data", "axes fraction"), xytext=(2, 2 + 11 * row),
                        textcoords="offset points", fontsize=8, ha="left", va="bottom", color=C_EVENT,
                        annotation_clip=False)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[-1, 0].set_xlim(*traj.time_span())
    handles, labels = axes[0, 0].get_legend_handles_labels()
    for _, label, ls in events:
        handles.append(matplotlib.lines.Line2D([], [], color=C_EVENT, lw=1.0, ls=ls))
        labels.append(label)
    if t_traverse is not None:
        handles.append(matplotlib.patches.Patch(color="0.88"))
        labels.append("traverse")
    leg_ax = fig.add_subplot(gs[3, :])
    leg_ax.axis("off")
    leg_ax.legend(handles, labels, loc="center", ncol=len(labels), fontsize=9, frameon=False)
    what = "gap pass marked" if events else "no gap pass in this run"
    fig.suptitle(f"Estimated vs ground-truth state (world frame; attitude Z-Y-X Euler, {what})\n{title[0]}",
                 color=title[1])
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# Histogram figures

# The exported buckets are log-linear (16 per octave ≈ 53 per decade), too fine to read on a log
# axis; regrouping gives a smooth shape. Narrow distributions get finer bins so they still show a
# shape, but never finer than the export resolves.
MIN_BINS_PER_DECADE, MAX_BINS_PER_DECADE, TARGET_BINS = 10, 40, 24


def bins_per_decade(lo_us, hi_us):
    decades = max(math.log10(hi_us / lo_us), 1e-3)
    return int(min(max(TARGET_BINS / decades, MIN_BINS_PER_DECADE), MAX_BINS_PER_DECADE))


def plain_log_ticks(ax):
    # '0.2', '5', '100' read faster than 2×10⁻¹; minor labels only when the range is short enough
    # for the major ticks alone to leave the axis nearly bare.
    fmt = matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}")
    ax.xaxis.set_major_formatter(fmt)
    lo, hi = ax.get_xlim()
    if math.log10(hi / lo) < 1.8:
        digits = "1235" if math.log10(hi / lo) < 0.8 else "25"
        ax.xaxis.set_minor_formatter(matplotlib.ticker.FuncFormatter(
            lambda v, _: f"{v:g}" if f"{v:g}".lstrip("0.")[:1] in digits else ""))
    else:
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.tick_params(axis="x", which="minor", labelsize=7.5)


def draw_hist(ax, h, unit="µs"):
    upper = np.array(h["upper_us"], dtype=float)
    count = np.array(h["count"], dtype=float)
    total = count.sum()
    if total <= 0:
        ax.text(0.5, 0.5, "no samples", transform=ax.transAxes, ha="center", va="center", color="0.4")
        ax.set_xticks([])
        ax.set_yticks([])
        return
    positive = upper[upper > 0]
    zeros = count[upper <= 0].sum()
    if positive.size == 0:
        # All samples in the zero bucket (lockstep lateness, or steps under 1 ns): a log axis has
        # nowhere to put them, so say it instead.
        ax.text(0.5, 0.5, f"all {int(total)} samples = 0 {unit}", transform=ax.transAxes,
                ha="center", va="center", color="0.3")
        ax.set_xticks([])
        ax.set_yticks([])
        return
    top = max(positive.max(), h["max"], h["p99"])
    bpd = bins_per_decade(positive.min(), top)
    lo = math.floor(math.log10(positive.min()) * bpd) / bpd
    hi = math.ceil(math.log10(top) * bpd + 1e-9) / bpd
    hi = max(hi, lo + 1.0 / bpd)
    edges = 10.0 ** np.arange(lo, hi + 0.5 / bpd, 1.0 / bpd)
    vals = np.where(upper > 0, upper, positive.min())  # zero bucket joins the lowest bin
    binned, _ = np.histogram(vals, bins=edges, weights=count)
    ax.stairs(binned, edges, fill=True, color="#9ecae1", edgecolor="#3182bd", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(edges[0] / 1.25, edges[-1] * 1.25)  # margin so edge bars and the max line stay visible
    plain_log_ticks(ax)
    ax.set_ylim(0.7, binned.max() * 3)
    fmt = lambda v: f"{v:.3g}"  # noqa: E731
    ax.axvline(h["p50"], color="#2ca02c", lw=1.5, label=f"p50 {fmt(h['p50'])} {unit}") if h["p50"] > 0 else None
    ax.axvline(h["p99"], color="#d62728", lw=1.5, label=f"p99 {fmt(h['p99'])} {unit}") if h["p99"] > 0 else None
    if h["max"] > 0:
        ax.axvline(h["max"], color="0.3", lw=1.0, ls=":", label=f"max {fmt(h['max'])} {unit}")
    extra = f", {int(zeros)} at 0" if zeros else ""
    ax.plot([], [], " ", label=f"n = {int(total)}{extra}")  # sample count in the legend
    ax.legend(fontsize=7.5, loc="upper right", framealpha=0.85)
    ax.grid(True, which="major", alpha=0.3)


def hist_grid(items, out, suptitle, title, xlabel, subtitle_of):
    n = len(items)
    ncols = min(3, n)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.3 * ncols, 3.0 * nrows + 0.8), constrained_layout=True,
                             squeeze=False)
    for ax, (name, h) in zip(axes.flat, items):
        draw_hist(ax, h)
        ax.set_title(subtitle_of(name), fontsize=10)
        ax.set_xlabel(xlabel, fontsize=9)
        ax.set_ylabel("count", fontsize=9)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.suptitle(f"{suptitle}\n{title[0]}", color=title[1])
    fig.savefig(out, dpi=DPI)
    plt.close(fig)


def plot_task_exec(tasks, summary, out, title):
    stats = (summary or {}).get("tasks", {}) if isinstance(summary, dict) else {}

    def subtitle(name):
        s = stats.get(name) if isinstance(stats, dict) else None
        if not isinstance(s, dict) or not isinstance(s.get("period_us"), (int, float)) or s["period_us"] <= 0:
            return name
        # The period is the budget the exec time has to fit in; overruns say whether it did.
        rate_hz = 1e6 / s["period_us"]
        rate = f"{rate_hz / 1000:g} kHz" if rate_hz >= 1000 else f"{rate_hz:g} Hz"
        extra = f", {s['overruns']} overruns" if isinstance(s.get("overruns"), int) else ""
        return f"{name}  ({rate}{extra})"

    items = [(name, t["exec_us"]) for name, t in tasks.items()]
    hist_grid(items, out, "Task execution time per step", title, "execution time [µs]", subtitle)


def plot_latency(lat, out, title):
    items = list(lat.items())
    hist_grid(items, out, "End-to-end latency", title, "latency [µs]", lambda n: n.replace("_to_", " → "))


# ---------------------------------------------------------------------------------------------


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(f"usage: {os.path.basename(argv[0])} DIR  (plots DIR/report/trajectory.csv and "
              "DIR/histograms.json into DIR/report/*.png)", file=sys.stderr)
        return 2
    d = argv[1]
    if not os.path.isdir(d):
        note(f"error: {d}: no such directory")
        return 2
    traj_path = os.path.join(d, "report", "trajectory.csv")
    hist_path = os.path.join(d, "histograms.json")
    summ_path = os.path.join(d, "summary.json")
    have_traj, have_hist = os.path.isfile(traj_path), os.path.isfile(hist_path)
    if not have_traj and not have_hist:
        note(f"error: {d}: nothing to plot (neither report/trajectory.csv nor histograms.json exists)")
        return 2
    try:
        summary = load_json(summ_path) if os.path.isfile(summ_path) else None
        if summary is not None and not isinstance(summary, dict):
            raise InputError(f"{summ_path}:1: expected a JSON object")
        traj = load_trajectory(traj_path) if have_traj else None
        hist = load_histograms(hist_path) if have_hist else None
    except InputError as e:
        note(f"error: {e}")
        return 2
    if summary is None:
        note(f"{summ_path} not found; titles will lack mission/seed/result")
    title = run_title(summary)

    out_dir = os.path.join(d, "report")
    os.makedirs(out_dir, exist_ok=True)
    written = []

    def emit(name, fn, *args):
        path = os.path.join(out_dir, name)
        fn(*args, path, title)
        written.append(path)

    if traj is None:
        why = "not found (run was not recorded)" if not have_traj else "has no data rows"
        note(f"{traj_path} {why}; skipping position.png, path.png, errors.png, modes.png, state.png")
    else:
        emit("position.png", plot_position, traj)
        emit("path.png", plot_path, traj)
        emit("errors.png", plot_errors, traj)
        emit("modes.png", plot_modes, traj)
        if traj.has_state():
            emit("state.png", plot_state, traj)
        else:
            note(f"{traj_path}: older export without velocity/attitude (lacks {', '.join(traj.state_missing)}); "
                 "skipping state.png (re-run `swiftlet report` to get it)")
    if hist is None:
        note(f"{hist_path} not found; skipping task_exec.png, latency.png")
    else:
        tasks, lat = hist
        if tasks:
            emit("task_exec.png", plot_task_exec, tasks, summary)
        else:
            note(f"{hist_path}: no tasks; skipping task_exec.png")
        if lat:
            emit("latency.png", plot_latency, lat)
        else:
            note(f"{hist_path}: no latency histograms; skipping latency.png")
    if not written:
        note(f"error: {d}: inputs held no data to plot")
        return 2
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
