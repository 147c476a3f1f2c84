#!/usr/bin/env python3
"""Figures of `beamguide campaign`: a heatmap per metric over each pair of grid
axes that runs.json lists under "heatmaps" (the campaign's `heatmaps:`, by
default the first two axes; one panel per variant, and their difference where
there are two; a cell reduces the other axes, seeds and samples by the
heatmap's over_others: worst, i.e. largest, the envelope's corners, mean or
best), a line per variant over a single grid axis, and
CDFs of every metric over random samples and seeds (with the paired variant
difference where there are two).

Usage: plot_campaign.py CAMPAIGN_DIR (with runs.json and campaign.csv).
"""
import csv
import json
import math
import sys
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402


def number(cell):
    try:
        return float(cell)
    except ValueError:
        return math.nan


def load(out):
    runs = json.loads((out / "runs.json").read_text())
    with open(out / "campaign.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    header = list(rows[0].keys()) if rows else []
    varied = runs["grid_keys"] + runs["sample_keys"]
    first = 5 + len(varied)
    metrics = header[first:header.index("status")] if rows else []
    return runs, [r for r in rows if r["status"] == "ok"], metrics


def finite(values):
    return [v for v in values if math.isfinite(v)]


def varies(rows, m):
    """A metric worth a figure: finite somewhere and not the same in every run."""
    return len(set(finite([number(r[m]) for r in rows]))) > 1


def mean(values):
    v = finite(values)
    return sum(v) / len(v) if v else math.nan


def worst(values):
    v = finite(values)
    return max(v) if v else math.nan


def best(values):
    v = finite(values)
    return min(v) if v else math.nan


REDUCE = {"worst": worst, "mean": mean, "best": best}


def heatmap_file(m, spec, first):
    """The first heatmap keeps the plain name; others name their axes."""
    if first:
        return f"heatmap_{m}.png"
    return f"heatmap_{m}__{spec['y'].replace('.', '-')}__{spec['x'].replace('.', '-')}.png"


def heatmaps(out, runs, rows, metrics):
    for i, spec in enumerate(runs["heatmaps"]):
        heatmap(out, runs, rows, metrics, spec, heatmap_file_first=(i == 0))


def heatmap(out, runs, rows, metrics, spec, heatmap_file_first):
    ky, kx = spec["y"], spec["x"]
    others = [k for k in runs["grid_keys"] if k not in (kx, ky)]
    reduce = REDUCE[spec["over_others"]]
    def axis(key):
        seen = []
        for r in runs["runs"]:
            if r["values"][key] not in seen:
                seen.append(r["values"][key])
        return seen
    ys, xs = axis(ky), axis(kx)
    variants = runs["variants"]
    for m in metrics:
        grids, missing = {}, {}
        for v in variants:
            cells = [[[number(r[m]) for r in rows if r["variant"] == v and r[ky] == y and r[kx] == x]
                      for x in xs] for y in ys]
            grids[v] = [[reduce(c) for c in row] for row in cells]
            missing[v] = [[sum(1 for x in c if not math.isfinite(x)) for c in row] for row in cells]
        if not varies(rows, m):
            continue
        panels = [(v, grids[v]) for v in variants]
        if len(variants) == 2:
            a, b = variants
            diff = [[gb - ga for ga, gb in zip(ra, rb)] for ra, rb in zip(grids[a], grids[b])]
            panels.append((f"{b} - {a}", diff))
        fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8), squeeze=False)
        values = finite([c for v in variants for row in grids[v] for c in row])
        lo, hi = (min(values), max(values)) if values else (0, 1)
        # a few cells far above the rest (an unstable corner) would flatten a linear scale
        log_scale = lo > 0 and hi / lo > 100
        for ax, (title, g) in zip(axes[0], panels):
            is_diff = " - " in title
            if is_diff:
                span = max([abs(c) for row in g for c in row if math.isfinite(c)] or [1.0]) or 1.0
                im = ax.imshow(g, origin="lower", cmap="RdBu_r", vmin=-span, vmax=span, aspect="auto")
            elif log_scale:
                im = ax.imshow(g, origin="lower", cmap="viridis", norm=LogNorm(vmin=lo, vmax=hi), aspect="auto")
            else:
                im = ax.imshow(g, origin="lower", cmap="viridis", vmin=lo, vmax=hi if hi > lo else lo + 1,
                               aspect="auto")
            for i, row in enumerate(g):
                for j, c in enumerate(row):
                    text = "-" if not math.isfinite(c) else f"{c:.3g}"
                    if others and not is_diff and missing[title][i][j] and math.isfinite(c):
                        text += f"\n+{missing[title][i][j]} nan"
                    # dark text on the bright end of viridis, light on the dark end
                    if log_scale and not is_diff and math.isfinite(c):
                        light = math.log(c / lo) < 0.6 * math.log(hi / lo)
                    else:
                        light = not is_diff and math.isfinite(c) and (c - lo) < 0.6 * (hi - lo)
                    ax.text(j, i, text, ha="center", va="center",
                            fontsize=8, color="w" if light else "k")
            ax.set_xticks(range(len(xs)), xs)
            ax.set_yticks(range(len(ys)), ys)
            ax.set_xlabel(kx)
            ax.set_ylabel(ky)
            ax.set_title(title)
            fig.colorbar(im, ax=ax, shrink=0.85)
        scale = ", log colour scale" if log_scale else ""
        how = (f"{spec['over_others']} over {' x '.join(k.split('.')[-1] for k in others)}, seeds and samples; "
               "'+k nan': runs without a value"
               if others else f"{spec['over_others']} over seeds and samples")
        # wrapped to the figure's width: one panel holds about 60 characters a line
        title = textwrap.fill(f"{m} ({how}; '-': no finite value{scale})", width=60 * len(panels))
        fig.suptitle(title, fontsize=9 if others else None)
        fig.tight_layout()
        fig.savefig(out / heatmap_file(m, spec, heatmap_file_first), dpi=100)
        plt.close(fig)


def lines(out, runs, rows, metrics):
    """One grid axis: each metric's mean per value, a line per variant."""
    key = runs["grid_keys"][0]
    xs = []
    for r in runs["runs"]:
        if r["values"][key] not in xs:
            xs.append(r["values"][key])
    for m in metrics:
        if not varies(rows, m):
            continue
        fig, ax = plt.subplots(figsize=(6, 3.8))
        for v in runs["variants"]:
            ys = [mean([number(r[m]) for r in rows if r["variant"] == v and r[key] == x]) for x in xs]
            ax.plot(range(len(xs)), ys, marker="o", label=v)
        ax.set_xticks(range(len(xs)), xs)
        ax.set_xlabel(key)
        ax.set_ylabel(m)
        ax.grid(alpha=0.3)
        ax.legend()
        ax.set_title(f"{m} (mean over seeds and samples)")
        fig.tight_layout()
        fig.savefig(out / f"axis_{m}.png", dpi=100)
        plt.close(fig)


def cdf(ax, values, label):
    v = sorted(finite(values))
    if v:
        # over all runs: a run where the metric is NaN (never settled) keeps the curve below 1
        ax.step(v, [(i + 1) / len(values) for i in range(len(v))], where="post",
                label=f"{label} ({len(v)} of {len(values)} finite)")


def cdfs(out, runs, rows, metrics):
    variants = runs["variants"]
    for m in metrics:
        if not varies(rows, m):
            continue
        by = {v: [number(r[m]) for r in rows if r["variant"] == v] for v in variants}
        two = len(variants) == 2
        fig, axes = plt.subplots(1, 2 if two else 1, figsize=(10 if two else 5.5, 3.8), squeeze=False)
        ax = axes[0][0]
        for v in variants:
            cdf(ax, by[v], v)
        ax.set_xlabel(m)
        ax.set_ylabel("fraction of runs")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
        ax.set_title(f"{m}: CDF per variant")
        if two:
            a, b = variants
            # paired by point and seed index: the variants share their random numbers
            pa = {(r["point"], r["seed_index"]): number(r[m]) for r in rows if r["variant"] == a}
            diffs = [number(r[m]) - pa[(r["point"], r["seed_index"])] for r in rows
                     if r["variant"] == b and (r["point"], r["seed_index"]) in pa]
            d = axes[0][1]
            cdf(d, diffs, f"{b} - {a}")
            d.axvline(0.0, color="k", lw=0.8)
            d.set_xlabel(f"{m}: {b} - {a}, same point and seed")
            d.grid(alpha=0.3)
            d.legend(loc="lower right")
            d.set_title("paired difference")
        fig.tight_layout()
        fig.savefig(out / f"cdf_{m}.png", dpi=100)
        plt.close(fig)


def main(out):
    out = Path(out)
    runs, rows, metrics = load(out)
    if not rows:
        print("plot_campaign.py: no ok runs, no figures", file=sys.stderr)
        return
    if runs.get("heatmaps"):
        heatmaps(out, runs, rows, metrics)
    elif len(runs["grid_keys"]) == 1:
        lines(out, runs, rows, metrics)
    if runs["sample_keys"] or runs["seeds_per_point"] > 1:
        cdfs(out, runs, rows, metrics)


if __name__ == "__main__":
    main(sys.argv[1])
