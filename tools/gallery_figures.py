#!/usr/bin/env python3
"""Figures of tools/gallery.sh that need a plot: the sample-count AOV as a heat image.
shrink stores a plot with a palette, as small as the documents want their pictures.

    gallery_figures.py samples SAMPLES.tif OUT.png
    gallery_figures.py shrink PLOT.png [--colors N]

SAMPLES.tif is a plate's samples.Y layer as a one-channel float TIFF, the counts themselves
(tools/gallery.sh writes it with oiiotool). The image is false-coloured on a linear scale from 0 to its largest count, with a
colour bar, as the thesis' figure 39 shows the cost of each pixel.
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402  (matplotlib's own dependency)


def read_tiff(path):
    """A one-channel float TIFF as rows from the top (Pillow comes with matplotlib)."""
    from PIL import Image

    with Image.open(path) as im:
        if im.mode != "F":
            raise SystemExit(f"{path}: expected a one-channel float TIFF, got mode {im.mode}")
        return np.asarray(im, dtype=np.float32)


def samples(tiff, png):
    img = read_tiff(tiff)
    h, w = img.shape
    top = float(img.max())
    fig, ax = plt.subplots(figsize=(7.2, 3.6), dpi=100)
    shown = ax.imshow(img, cmap="inferno", vmin=0, vmax=top, interpolation="antialiased")
    ax.set_axis_off()
    bar = fig.colorbar(shown, ax=ax, fraction=0.046, pad=0.02)
    bar.set_label("density samples per pixel", fontsize=8)
    bar.ax.tick_params(labelsize=7)
    ax.set_title(f"samples.Y, {w}x{h}: mean {img.mean():.1f}, largest {top:.0f}", fontsize=8)
    fig.tight_layout(pad=0.3)
    fig.savefig(png)
    shrink(png)
    print(f"samples: {w}x{h}, mean {img.mean():.2f}, largest {top:.0f} -> {png}")


def shrink(png, colors=256):
    """A figure (flat colours, one colour ramp) to a palette: a third of the bytes or less."""
    from PIL import Image

    with Image.open(png) as im:
        small = im.convert("RGB").quantize(colors=colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    small.save(png, optimize=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    s = sub.add_parser("samples")
    s.add_argument("tiff")
    s.add_argument("png")
    k = sub.add_parser("shrink", help="a plot PNG to a 256-colour palette, in place")
    k.add_argument("png")
    k.add_argument("--colors", type=int, default=256, help="palette size, 2..256 (default 256)")
    a = ap.parse_args()
    if a.what == "samples":
        samples(a.tiff, a.png)
    else:
        shrink(a.png, a.colors)
    return 0


if __name__ == "__main__":
    sys.exit(main())
