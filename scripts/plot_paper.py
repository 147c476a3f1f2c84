#!/usr/bin/env python3
"""Figures of `beamguide paper` that correspond to the paper's Figs. 4-11.

Usage: plot_paper.py OUT_DIR (the folder with one run folder per experiment).
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from timeseries import read_timeseries  # noqa: E402  (scripts/timeseries.py)


def load(out, key):
    return read_timeseries(Path(out) / key)


def band(ax):
    for b in (0.12, -0.12):
        ax.axhline(b, color="k", ls=":", lw=0.8)


def compare(out, keys, labels, column, ylabel, title, name, show_band=True):
    fig, ax = plt.subplots(figsize=(8, 4))
    for key, label in zip(keys, labels):
        c = load(out, key)
        ax.plot(c["time_s"], c[column], lw=1.0, label=label)
    if show_band:
        band(ax)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(Path(out) / name, dpi=110)
    plt.close(fig)


def two_panel(out, keys, labels, title, name, error_column="true_y_mm"):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for key, label in zip(keys, labels):
        c = load(out, key)
        a1.plot(c["time_s"], c[error_column], lw=1.0, label=label)
        a2.plot(c["time_s"], c["qd2_motion_rad_s"], lw=1.0, label=label)
        lost = [t for t, m in zip(c["time_s"], c["mode"]) if m not in ("tracking", "joint")]
        if lost:
            for a in (a1, a2):
                a.axvspan(min(lost), max(lost), color="0.9", zorder=0)
    band(a1)
    a1.set_ylabel("tip error (mm)")
    a2.set_ylabel("joint-2 speed ref, no dither (rad/s)")
    a2.set_xlabel("time (s)")
    a1.set_title(title)
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(Path(out) / name, dpi=110)
    plt.close(fig)


def main(out):
    compare(out, ["impulse_joint", "impulse_endpoint"], ["joint control (Fig. 4)", "endpoint control (Fig. 5)"],
            "true_y_mm", "tip error, flexible axis (mm)", "Impulse response (paper Figs. 4-5)",
            "fig04_05_impulse.png")
    compare(out, ["impulse_endpoint"], ["endpoint control"], "qd2_motion_rad_s", "joint-2 speed ref, no dither (rad/s)",
            "Joint-2 speed reference after the impulse (paper Fig. 6)", "fig06_impulse_speed_ref.png",
            show_band=False)
    compare(out, ["load_joint", "load_endpoint"], ["joint control (Fig. 7)", "endpoint control (Fig. 8)"],
            "true_y_mm", "tip error, flexible axis (mm)", "5 N constant load (paper Figs. 7-8)", "fig07_08_load.png")
    compare(out, ["load_endpoint"], ["endpoint control"], "qd2_motion_rad_s", "joint-2 speed ref, no dither (rad/s)",
            "Joint-2 speed reference under the 5 N load (paper Fig. 9)", "fig09_load_speed_ref.png",
            show_band=False)
    two_panel(out, ["tracking_paper_along", "tracking_improved_along"], ["1987 law", "improved law"],
              "Tracking a beam accelerating to 0.1 m/s along link 2 (paper Fig. 10)", "fig10_tracking.png",
              error_column="true_x_mm")
    two_panel(out, ["tracking_improved_across"], ["improved law"],
              "Tracking at 0.1 m/s across link 2 (flexible axis)", "fig10b_tracking_across.png")
    two_panel(out, ["reacquisition"], ["endpoint control"],
              "Beam lost, autonomous motion, re-acquisition (paper Fig. 11; grey: beam not tracked)",
              "fig11_reacquisition.png")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_paper.py OUT_DIR", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
