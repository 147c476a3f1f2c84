#!/usr/bin/env python3
"""Bode plots of one `beamguide identify` folder (frf.csv, loop.json -> bode.png).

Top: the arm's measured response H = tip speed / commanded tool speed (gain
and phase). Bottom: the loop L = C P e^(-j w delay) with the scenario's
follower gains, and the sensitivity |S| = |1 / (1 + L)|, with the margins.
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(folder):
    folder = Path(folder)
    with open(folder / "frf.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    loop = json.loads((folder / "loop.json").read_text())
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    f = col["frequency_hz"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    ax[0][0].loglog(f, col["h_gain"], "o-", ms=3)
    ax[0][0].axhline(1.0, color="grey", lw=0.8)
    ax[0][0].set_ylabel("|H| (tip speed / command)")
    ax[0][0].set_title("arm, tool axis %s (bias %.3g m/s, amplitude %.3g m/s)"
                       % (loop["axis"], loop["bias_speed_m_s"], loop["amplitude_m_s"]))
    ax[1][0].semilogx(f, np.degrees(np.unwrap(np.radians(col["h_phase_deg"]))), "o-", ms=3)
    ax[1][0].set_ylabel("phase of H (deg)")
    ax[1][0].set_xlabel("frequency (Hz)")
    ax[0][1].loglog(f, col["loop_gain"], "o-", ms=3, label="|L|")
    ax[0][1].loglog(f, col["sensitivity_gain"], "s-", ms=3, label="|S|")
    ax[0][1].axhline(1.0, color="grey", lw=0.8)
    fol = loop["follower"]
    ax[0][1].set_title("loop with kp %.3g, ki %.3g, g %.3g at %.3g Hz (Q %.2g)"
                       % (fol["kp_per_s"], fol["ki_per_s2"], fol["damping_gain_per_s"], fol["mode_hz"],
                          fol["bandpass_q"]))
    ax[0][1].legend()
    phase = np.degrees(np.unwrap(np.radians(col["loop_phase_deg"])))  # continuous through -180
    ax[1][1].semilogx(f, phase, "o-", ms=3)
    ax[1][1].axhline(-180.0, color="grey", lw=0.8)
    ax[1][1].set_ylabel("phase of L (deg)")
    ax[1][1].set_xlabel("frequency (Hz)")

    def fmt(key, unit):
        v = loop.get(key)
        return "-" if v is None else "%.3g %s" % (v, unit)

    ax[1][1].text(0.02, 0.04, "crossover %s, phase margin %s\ngain margin %s, peak |S| %.2f at %.2f Hz"
                  % (fmt("crossover_hz", "Hz"), fmt("phase_margin_deg", "deg"), fmt("gain_margin_db", "dB"),
                     loop["peak_sensitivity"], loop["peak_sensitivity_hz"]),
                  transform=ax[1][1].transAxes, fontsize=9, va="bottom")
    for a in ax.flat:
        a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(folder / "bode.png", dpi=100)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_frf.py IDENTIFY_FOLDER")
    main(sys.argv[1])
