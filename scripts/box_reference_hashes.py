#!/usr/bin/env python3
"""Hashes of box-filtered renders made by mcrt before reconstruction filters existed, for
crates/mcrt/tests/suite/filters.rs (`the_box_filter_gives_the_images_of_before`).

Each EXR was rendered by the mcrt binary of commit be40aa3 with
    mcrt render SCENE --spp 8 --size 64x48 --threads 2 -o SCENE.exr
(seed 0, the scene's own integrator). The hash is FNV-1a (64 bit) over the little-endian
bytes of the f32 values R, G, B, variance.R, variance.G, variance.B of every pixel, row by
row. The EXR files are read with Mitsuba 3's Bitmap (pip install mitsuba).

    python3 scripts/box_reference_hashes.py DIR_WITH_EXRS
"""
import struct
import sys

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")


def fnv1a(data: bytes) -> int:
    h = 0xCBF29CE484222325
    for b in data:
        h ^= b
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


for scene in ["cornell", "cornell-spheres", "veach-mis", "cornell-glossy"]:
    bmp = mi.Bitmap(f"{sys.argv[1]}/{scene}.exr")
    names = [f.name for f in bmp.struct_()]
    arr = np.array(bmp, copy=False).astype(np.float32)
    cols = [names.index(n) for n in ["R", "G", "B", "variance.R", "variance.G", "variance.B"]]
    data = arr[:, :, cols].astype("<f4").tobytes()
    print(f'("{scene}", 0x{fnv1a(data):016x}),')
