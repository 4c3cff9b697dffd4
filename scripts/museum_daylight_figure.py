#!/usr/bin/env python3
"""docs/images/museum_daylight_glare.png: the museum's IR ceiling camera with the world effects.

    /usr/bin/python3 scripts/museum_daylight_figure.py [--omnisim build/omnisim] [--out docs/images]

Renders scenes/museum_domus.yaml's IR fisheye three times with `omnisim render`: as before
(`ceiling_ir`), with the daylight through the window band (`--daylight`), and with the daylight,
the lamps' reflections in its glass and the lens's bloom and veiling glare (`ceiling_ir_glare
--daylight --reflections`), side by side; below them the window band's part of each, enlarged
3x (nearest neighbour). Needs numpy and OpenCV's Python module (python3-opencv).
"""
import argparse
import os
import subprocess
import tempfile

import cv2
import numpy as np

PANELS = [
    ("ceiling_ir", []),
    ("ceiling_ir", ["--daylight"]),
    ("ceiling_ir_glare", ["--daylight", "--reflections"]),
]
CROP = (slice(45, 125), slice(210, 410))  # rows, columns of the window band seen from the robot


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--omnisim", default="build/omnisim")
    parser.add_argument("--out", default="docs/images")
    args = parser.parse_args()
    images = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (camera, flags) in enumerate(PANELS):
            path = os.path.join(tmp, f"{k}.png")
            subprocess.run([args.omnisim, "render", "scenes/museum_domus.yaml", "--camera", camera,
                            "--out", path] + flags, check=True, stdout=subprocess.DEVNULL)
            images.append(cv2.imread(path))
    gap = 8
    top = np.full((images[0].shape[0], 3 * images[0].shape[1] + 2 * gap, 3), 255, np.uint8)
    crops = [cv2.resize(im[CROP], None, fx=3, fy=3, interpolation=cv2.INTER_NEAREST) for im in images]
    bottom = np.full((crops[0].shape[0], top.shape[1], 3), 255, np.uint8)
    for k in range(3):
        x = k * (images[0].shape[1] + gap)
        top[:, x:x + images[0].shape[1]] = images[k]
        cx = x + (images[0].shape[1] - crops[k].shape[1]) // 2
        bottom[:, cx:cx + crops[k].shape[1]] = crops[k]
    figure = np.vstack([top, np.full((gap, top.shape[1], 3), 255, np.uint8), bottom])
    out = os.path.join(args.out, "museum_daylight_glare.png")
    cv2.imwrite(out, figure)
    print("wrote", out)


if __name__ == "__main__":
    main()
