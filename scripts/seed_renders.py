#!/usr/bin/env python3
"""Renders the seed papers' cameras (docs/rendering.md's table) and the README's strip.

    /usr/bin/python3 scripts/seed_renders.py [--omnisim build/omnisim] [--out docs/images]

Each frame is `omnisim render SCENE --camera NAME` at its camera's own resolution; the strip
(seed_renders.png) puts one camera of each of the four seed systems side by side, each scaled
to 240 rows (whole-pixel box averaging, no interpolation) with a white border. Needs numpy and
matplotlib (Debian's python3-matplotlib) only to read and write the PNGs.
"""
import argparse
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

# (scene, camera, file name); the ones marked for the strip, in the strip's order.
FRAMES = [
    ("scenes/msl_sun2004.yaml", "omni", "render_msl_sun2004_omni.png", 0),
    ("scenes/msl_stuttgart.yaml", "omni", "render_msl_stuttgart_omni.png", 1),
    ("scenes/msl_stuttgart.yaml", "front", "render_msl_stuttgart_front.png", 2),
    ("scenes/vertical_stereo.yaml", "lower", "render_vertical_stereo_lower.png", 3),
    ("scenes/vertical_stereo.yaml", "upper", "render_vertical_stereo_upper.png", None),
    ("scenes/museum_domus.yaml", "ceiling", "render_museum_domus_ceiling.png", 4),
    ("scenes/museum_domus.yaml", "ceiling_ir", "render_museum_domus_ceiling_ir.png", None),
    ("scenes/msl_8robots.yaml", "omni_cyan_4", "render_msl_8robots_omni_cyan_4.png", None),
]
ROWS = 240
BORDER = 3


def to_rows(image, rows):
    """Scales an RGB image to `rows` rows by an integer box average (down) or repetition (up)."""
    h = image.shape[0]
    if h == rows:
        return image
    if h % rows == 0:
        k = h // rows
        w = image.shape[1] // k * k
        return image[: rows * k, :w].reshape(rows, k, w // k, k, 3).mean(axis=(1, 3))
    if rows % h == 0:
        return np.repeat(np.repeat(image, rows // h, axis=0), rows // h, axis=1)
    raise SystemExit(f"seed_renders: cannot scale {h} rows to {rows} by a whole factor")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--omnisim", default="build/omnisim")
    parser.add_argument("--out", default="docs/images")
    args = parser.parse_args()
    strip = {}
    for scene, camera, name, slot in FRAMES:
        path = os.path.join(args.out, name)
        subprocess.run([args.omnisim, "render", scene, "--camera", camera, "--out", path], check=True,
                       stdout=subprocess.DEVNULL)
        if slot is not None:
            strip[slot] = to_rows(mpimg.imread(path)[:, :, :3], ROWS)
    tiles = []
    for slot in sorted(strip):
        tile = strip[slot]
        framed = np.ones((ROWS + 2 * BORDER, tile.shape[1] + 2 * BORDER, 3))
        framed[BORDER:-BORDER, BORDER:-BORDER] = tile
        tiles.append(framed)
    out = os.path.join(args.out, "seed_renders.png")
    mpimg.imsave(out, np.clip(np.hstack(tiles), 0.0, 1.0))
    print(f"wrote {len(FRAMES)} frames and {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
