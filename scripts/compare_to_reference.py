#!/usr/bin/env python3
"""Compares an mcrt render (EXR with a `variance` layer) with a reference EXR.

Usage: python compare_to_reference.py MCRT.exr REFERENCE.exr [--ref-spp N --spp M]

Prints the per-channel image means and their relative difference, and per-pixel
z = (mcrt - ref) / sqrt(var_mcrt * (1 + spp/ref_spp)): the mean of z^2 (1 when the
difference is noise), and the share of pixels beyond |z| > 3 and > 4 (0.27% and 0.006%
for normal noise; heavier tails at low spp are expected from fireflies).
Needs numpy and an EXR reader (Mitsuba's Bitmap, as in ../shared/mitsuba/render.py's venv).
"""
import argparse
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_rgb")


def load(path):
    bmp = mi.Bitmap(path)
    chans = {}
    for name, b in bmp.split():
        chans[name] = np.array(b)
    return bmp, np.array(bmp)


ap = argparse.ArgumentParser()
ap.add_argument("image")
ap.add_argument("reference")
ap.add_argument("--spp", type=float, default=1024)
ap.add_argument("--ref-spp", type=float, default=16384)
a = ap.parse_args()
# channels by name (the file also holds mcrt's `count` layer)
bmp = mi.Bitmap(a.image)
names = [f.name for f in bmp.struct_()]
img = np.array(bmp).astype(np.float64)
try:
    rgb = img[..., [names.index(c) for c in ("R", "G", "B")]]
    var = img[..., [names.index("variance." + c) for c in ("R", "G", "B")]]
except ValueError:
    raise SystemExit(f"error: {a.image}: needs the channels R, G, B and variance.R/G/B, has {names}")
ref = np.array(mi.Bitmap(a.reference)).astype(np.float64)[..., :3]
for c, n in enumerate("RGB"):
    m, r = rgb[..., c].mean(), ref[..., c].mean()
    print(f"{n}: mcrt {m:.6f}  reference {r:.6f}  relative difference {100 * (m - r) / r:+.3f}%")
ok = var > 0
z = (rgb - ref)[ok] / np.sqrt(var[ok] * (1 + a.spp / a.ref_spp))
print(f"pixels x channels with variance: {ok.sum()}, mean z^2 = {np.mean(z * z):.3f}, "
      f"|z|>3: {100 * np.mean(np.abs(z) > 3):.3f}%, |z|>4: {100 * np.mean(np.abs(z) > 4):.4f}%, max |z| = {np.abs(z).max():.2f}")
