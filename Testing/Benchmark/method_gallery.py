#!/usr/bin/python3
"""The README's picture: the built-in mesh rendered by every hexvolume-render method,
side by side, each labelled with its RMSE against the reference method.

Usage (after `source build/hexvolume-env.sh`, under Xvfb):
  python3 Testing/Benchmark/method_gallery.py docs/images/methods.png [--tf peaks]"""
import argparse
import os
import subprocess
import tempfile

import numpy as np
import vtk  # noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy


def read_png(path):
    reader = vtk.vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[::-1, :, :3]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("output")
    parser.add_argument("--tf", default="default")
    parser.add_argument("--size", type=int, default=200)
    args = parser.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    methods = subprocess.run(["hexvolume-render", "--list-methods"], capture_output=True, text=True,
                             check=True).stdout.split()
    methods = ["reference"] + [m for m in methods if m != "reference"]
    images = {}
    with tempfile.TemporaryDirectory() as tmp:
        for m in methods:
            out = os.path.join(tmp, m + ".png")
            subprocess.run(["hexvolume-render", "--method", m, "--tf", args.tf, "--size",
                            "%dx%d" % (args.size, args.size), "--output", out], check=True, capture_output=True)
            images[m] = read_png(out).astype(np.float64)
    fig, axes = plt.subplots(1, len(methods), figsize=(1.9 * len(methods), 2.3))
    for ax, m in zip(axes, methods):
        ax.imshow(images[m].astype(np.uint8))
        ax.set_xticks([])
        ax.set_yticks([])
        if m == "reference":
            ax.set_title("reference (CPU)", fontsize=8)
        else:
            rmse = float(np.sqrt(np.mean((images[m] - images["reference"]) ** 2)))
            ax.set_title("%s\nRMSE %.2f/255" % (m, rmse), fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
