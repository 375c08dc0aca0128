#!/usr/bin/env python3
"""Time-vs-error plot of bench_accuracy's CSV (see bench/ACCURACY.md).

    python3 bench/accuracy_plot.py DIR/accuracy.csv DIR/accuracy.png [--metric common_rmse]
                                   [--preset "convergent s32 ds2 off"] [--summary]
(rows of family "preset", from bench_accuracy --preset FILE, are highlighted too.)

Left panel: every point (one marker per scene, colour per integration mode), the original
default of each scene as a black-edged star. Right panel: each configuration averaged over the
scenes (time: geometric mean of time / the scene's default time; error: mean of the metric),
one marker per parameter family (downsample x jitter frames, light variants, the march's big
steps / early termination switches; the exact references are ds1 jitter off), the Pareto front
as a line, the default and the preset (when named) highlighted. Both axes log. --summary draws the right panel
alone, small enough for the documents (tools/gallery.sh).
"""
import argparse
import csv
import math
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(r):
    s = f"{r['mode']} s{r['steps']} ds{r['downsample']} {r['jitter']}"
    if r["jitter"] != "off":
        s += f"x{r['frames']}"
    if r["slow_lighting"] == "1":
        s += " slow"
    if r["random_unit_sphere"] == "1":
        s += " rus"
    if r.get("big_steps", "1") == "0":
        s += " nobig"
    if r.get("early_termination", "0.99") != "0.99":
        s += f" et{r['early_termination']}"
    if float(r.get("light_cutoff", "0") or 0) > 0:  # (else a cutoff point would be averaged with its twin)
        s += f" lc{r['light_cutoff']}"
    if r["family"] == "preset":
        s += " (preset file)"
    return s


def family(r):
    """parameter family: the downsample (marker) and whether jitter is on (filled) or off (hollow)."""
    if r["family"] == "light":
        return "light cone variants"
    if r["family"] == "shortcut":
        return "march shortcut switches"
    return f"ds{r['downsample']} " + ("jitter off" if r["jitter"] == "off" else "blue jitter x1..8")


FAMILY_MARKERS = {"ds1": "o", "ds2": "s", "ds4": "^", "light": "D", "march": "P"}


def pareto(points):
    """points: (x, y, payload); the lower-left front, sorted by x."""
    front, best = [], math.inf
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best:
            best = p[1]
            front.append(p)
    return front


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--metric", default="common_rmse",
                    help="error column: {own,common,orig}_{rmse,relmse,maxabs,flip} (default common_rmse)")
    ap.add_argument("--preset", default=None, help="configuration label to highlight, as in accuracy.md")
    ap.add_argument("--summary", action="store_true", help="only the panel averaged over the scenes, small")
    a = ap.parse_args()

    rows = list(csv.DictReader(open(a.csv)))
    if not rows:
        raise SystemExit("empty CSV")
    m = a.metric
    floor = min((float(r[m]) for r in rows if float(r[m]) > 0), default=1e-6) * 0.5
    scenes = sorted({r["scene"] for r in rows}, key=[r["scene"] for r in rows].index)
    markers = ["o", "s", "^", "v", "D", "P", "X", "<", ">", "h"]
    colours = {"reference": "tab:blue", "convergent": "tab:orange"}
    default = {r["scene"]: r for r in rows if r["is_default"] == "1"}

    if a.summary:
        fig, ax2 = plt.subplots(figsize=(10, 5), dpi=100)
        ax1 = None
    else:
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(16, 7))
    for i, sc in enumerate(scenes if ax1 else []):
        for mode, col in colours.items():
            pts = [r for r in rows if r["scene"] == sc and r["mode"] == mode]
            ax1.scatter([float(r["time_s"]) for r in pts], [max(float(r[m]), floor) for r in pts],
                        marker=markers[i % len(markers)], s=14, c=col, alpha=0.45,
                        label=f"{sc} ({mode})")
        d = default.get(sc)
        if d:
            ax1.scatter([float(d["time_s"])], [max(float(d[m]), floor)], marker="*", s=260, c="gold",
                        edgecolors="black", zorder=5)
        front = pareto([(float(r["time_s"]), max(float(r[m]), floor), r) for r in rows if r["scene"] == sc])
        ax1.plot([p[0] for p in front], [p[1] for p in front], "-", lw=0.8, c="grey", alpha=0.7)
    if ax1:
        ax1.set_xscale("log")
        ax1.set_yscale("log")
        ax1.set_xlabel("median wall time of a plate (s)")
        ax1.set_ylabel(m)
        ax1.set_title(f"every point ({rows[0]['width']}x{rows[0]['height']}); star: the original default; "
                      "grey: per-scene Pareto front", fontsize=9)
        ax1.legend(fontsize=6, ncol=2)
        ax1.grid(True, which="both", alpha=0.2)

    # aggregate per configuration over scenes
    agg = defaultdict(list)
    for r in rows:
        agg[label(r)].append(r)
    pts = []
    for lab, rs in agg.items():
        tr = math.exp(sum(math.log(float(r["time_s"]) / float(default[r["scene"]]["time_s"])) for r in rs) / len(rs))
        err = sum(float(r[m]) for r in rs) / len(rs)
        pts.append((tr, max(err, floor), rs[0]))
    fams = sorted({family(p[2]) for p in pts})
    for f in fams:
        mk = FAMILY_MARKERS[f.split()[0] if f.startswith("ds") or f.startswith("march") else "light"]
        for mode, col in colours.items():
            sel = [p for p in pts if family(p[2]) == f and p[2]["mode"] == mode]
            if sel:
                hollow = "off" in f
                ax2.scatter([p[0] for p in sel], [p[1] for p in sel], marker=mk, s=34,
                            facecolors="none" if hollow else col, edgecolors=col, alpha=0.75,
                            label=f"{f} ({mode})")
    front = pareto(pts)
    ax2.plot([p[0] for p in front], [p[1] for p in front], "-", c="black", lw=1.2, label="Pareto front")
    last = None
    for p in front:
        # small: label the front's points only where they stand apart (a label per x octave)
        if a.summary and last is not None and p[0] < last * 2:
            continue
        last = p[0]
        ax2.annotate(label(p[2]), (p[0], p[1]), fontsize=6, xytext=(4, 3), textcoords="offset points")
    for p in pts:
        if p[2]["is_default"] == "1":
            ax2.scatter([p[0]], [p[1]], marker="*", s=320, c="gold", edgecolors="black", zorder=5,
                        label="original default (ref s128 ds2 blue x1)")
            ax2.axhline(p[1], c="gold", lw=0.8, ls="--")
            ax2.axvline(0.25, c="red", lw=0.8, ls="--", label="quarter of the default's time")
        if (a.preset and label(p[2]) == a.preset) or p[2]["family"] == "preset":
            ax2.scatter([p[0]], [p[1]], marker="*", s=320, c="lime", edgecolors="black", zorder=6,
                        label=f"preset: {label(p[2])}")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlabel("time / the default's time (geometric mean over scenes)")
    ax2.set_ylabel(f"mean {m} over scenes")
    ax2.set_title(f"configurations averaged over the {len(scenes)} scenes"
                  + (f" ({rows[0]['width']}x{rows[0]['height']})" if a.summary else ""), fontsize=9)
    if a.summary:
        ax2.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    else:
        ax2.legend(fontsize=6, ncol=2)
    ax2.grid(True, which="both", alpha=0.2)
    fig.tight_layout()
    fig.savefig(a.png, dpi=100 if a.summary else 130)
    print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
