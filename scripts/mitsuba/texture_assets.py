"""The image and mesh files of the textured test scenes in crates/mcrt/tests/data/mitsuba/.

Writes, next to the scenes:
- tiles.png: 16 x 12 pixels, 8-bit sRGB: a colour ramp (red across, green down) with a
  darker cross, so that every texel differs from its neighbours, and the row and column
  orders, filters and wrap modes all show in an image;
- rough.png: 8 x 8 pixels, 8-bit grey: roughness values from 0.12 to 0.78, for `raw` use;
- normal.png: 32 x 32 pixels, 8-bit RGB, a tangent-space normal map (for `raw` use) of
  round bumps, each tilted towards +x so that the tangent's direction shows, with a flat
  border between them;
- height.png: 32 x 32 pixels, 8-bit grey, a height field (for `raw` use) of smooth ridges
  along u and round bumps, for bump maps;
- uvsphere.obj: a UV sphere of 16 x 8 quads (as triangles) with `vt` texture coordinates and
  `vn` normals, the seam and the poles repeating their vertices.

    python3 scripts/mitsuba/texture_assets.py
"""
import math, os
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_rgb")
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "crates", "mcrt", "tests", "data", "mitsuba")

w, h = 16, 12
img = np.zeros((h, w, 3), dtype=np.uint8)
for y in range(h):
    for x in range(w):
        r, g, b = 40 + 13 * x, 40 + 17 * y, 90 + 7 * ((x * 3 + y * 5) % 16)
        if x == 5 or y == 4:
            r, g, b = r // 3, g // 3, b // 3
        img[y, x] = [r, g, b]
mi.Bitmap(img).write(os.path.join(here, "tiles.png"))

rough = np.zeros((8, 8), dtype=np.uint8)
for y in range(8):
    for x in range(8):
        rough[y, x] = 30 + 24 * ((x + 2 * y) % 8)
mi.Bitmap(rough, pixel_format=mi.Bitmap.PixelFormat.Y).write(os.path.join(here, "rough.png"))

n = 32
nm = np.zeros((n, n, 3), dtype=np.uint8)
for y in range(n):
    for x in range(n):
        # four bumps per side, cells of 8 texels; inside a cell, a dome of radius 3.5
        cx, cy = (x % 8) - 3.5, (y % 8) - 3.5
        r2 = cx * cx + cy * cy
        gx, gy = (-0.35 * cx + 0.25, -0.35 * cy) if r2 < 12.25 else (0.0, 0.0)
        v = np.array([-gx, -gy, 1.0])
        v /= np.linalg.norm(v)
        nm[y, x] = np.round((v + 1) / 2 * 255)
mi.Bitmap(nm).write(os.path.join(here, "normal.png"))

hm = np.zeros((32, 32), dtype=np.uint8)
for y in range(32):
    for x in range(32):
        v = 0.5 + 0.25 * math.sin(2 * math.pi * x / 16) + 0.2 * math.cos(2 * math.pi * y / 8) * math.sin(2 * math.pi * x / 32)
        hm[y, x] = round(255 * min(max(v, 0), 1))
mi.Bitmap(hm, pixel_format=mi.Bitmap.PixelFormat.Y).write(os.path.join(here, "height.png"))

nu, nv = 16, 8
with open(os.path.join(here, "uvsphere.obj"), "w") as f:
    f.write("# a UV sphere of %d x %d quads, with texture coordinates and normals\n" % (nu, nv))
    for j in range(nv + 1):
        th = math.pi * j / nv
        for i in range(nu + 1):
            ph = 2 * math.pi * i / nu
            p = (math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph))
            f.write("v %.6f %.6f %.6f\n" % p)
            f.write("vn %.6f %.6f %.6f\n" % p)
            f.write("vt %.6f %.6f\n" % (i / nu, 1 - j / nv))
    for j in range(nv):
        for i in range(nu):
            a = j * (nu + 1) + i + 1
            b, c, d = a + 1, a + nu + 2, a + nu + 1
            # counter-clockwise seen from outside
            f.write("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, b, b, b, c, c, c))
            f.write("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, c, c, c, d, d, d))
print("wrote tiles.png, rough.png, normal.png, height.png, uvsphere.obj in", os.path.normpath(here))
