#!/usr/bin/env python3
"""Meshes of several sizes in the ray-benchmark formats, for the BVH's scaling table.

    python3 scripts/raybench_sizes.py OUT_DIR [N ...]

For each triangle count N (default 10000 100000 1000000 8000000) writes OUT_DIR/bumpy-N.mesh,
a sphere with bumps (`bumpy`, which scripts/mesh_render_vs_mitsuba.sh writes as OBJ: k x 2k
quads of a UV sphere, two triangles each), and OUT_DIR/bumpy-N.incoherent.rays, 10^6 rays with origins
uniform in the mesh's bounding box and directions uniform on the sphere (fixed seed). The
formats are those of the shared raybench inputs (24-byte header, little-endian), so both
`mcrt raybench` and the Embree baseline read them:

    for n in 10000 100000 1000000 8000000; do
        MESHES=bumpy-$n RAYSETS=incoherent scripts/raybench_vs_embree.sh EMBREE_BENCH OUT_DIR 2
    done
"""

import struct
import sys

import numpy as np


def bumpy(n):
    """A sphere of radius 1 about (0, 1, 0) with bumps of 4% along both angles, as about n
    triangles: vertices (float32) and 0-based faces (uint32)."""
    k = max(4, int(round((n / 4) ** 0.5)))
    th = np.linspace(0.0, np.pi, k + 1)
    ph = np.linspace(0.0, 2 * np.pi, 2 * k + 1)[:-1]
    t, p = np.meshgrid(th, ph, indexing="ij")
    r = 1.0 + 0.04 * np.sin(24 * t) * np.sin(24 * p)
    v = np.stack([r * np.sin(t) * np.cos(p), 1.0 + r * np.cos(t), r * np.sin(t) * np.sin(p)], axis=-1).reshape(-1, 3)
    i = np.arange(k)[:, None] * (2 * k)
    j = np.arange(2 * k)[None, :]
    a = (i + j).ravel()
    b = (i + (j + 1) % (2 * k)).ravel()
    c, d = a + 2 * k, b + 2 * k
    f = np.concatenate([np.stack([a, b, c], 1), np.stack([b, d, c], 1)])
    return v.astype("<f4"), f.astype("<u4")


def main():
    out = sys.argv[1]
    sizes = [int(x) for x in sys.argv[2:]] or [10000, 100000, 1000000, 8000000]
    rng = np.random.default_rng(20261217)
    for n in sizes:
        v, f = bumpy(n)
        with open(f"{out}/bumpy-{n}.mesh", "wb") as fh:
            fh.write(b"RBMESH1\0" + struct.pack("<4I", 1, len(v), len(f), 0))
            fh.write(v.tobytes())
            fh.write(f.tobytes())
        lo, hi = v.min(axis=0), v.max(axis=0)
        m = 1_000_000
        o = lo + rng.random((m, 3)) * (hi - lo)
        d = rng.normal(size=(m, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        rays = np.concatenate([o, d, np.zeros((m, 1)), np.full((m, 1), np.inf)], axis=1).astype("<f4")
        with open(f"{out}/bumpy-{n}.incoherent.rays", "wb") as fh:
            fh.write(b"RBRAYS1\0" + struct.pack("<4I", 1, m, 8, 0))
            fh.write(rays.tobytes())
        print(f"{out}/bumpy-{n}: {len(v)} vertices, {len(f)} triangles", file=sys.stderr)


if __name__ == "__main__":
    main()
