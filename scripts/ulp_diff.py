#!/usr/bin/env python3
"""Differences between two EXR files of the same size, in units in the last place of f32:
for each layer, how many values differ and by how many ulps at most.
Used for docs/cluster.md (the merge of parts against the whole render). Needs mitsuba
(pip), only to read EXR files.
    python3 scripts/ulp_diff.py A.exr B.exr
"""
import sys

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")


def layers(path):
    return {name: np.array(img, dtype=np.float32) for name, img in mi.Bitmap(path).split()}


a, b = layers(sys.argv[1]), layers(sys.argv[2])
for name in sorted(set(a) & set(b)):
    x, y = a[name].view(np.int32).astype(np.int64), b[name].view(np.int32).astype(np.int64)
    d = np.abs(x - y)
    print(f"{name}: {int((d > 0).sum())} of {d.size} values differ, by at most {int(d.max())} ulp")
