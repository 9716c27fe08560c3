#!/usr/bin/env python3
"""Reference mesh files for the tests of mcrt's serialized and PLY readers.

    python3 scripts/mesh_reference_files.py

writes, into crates/mcrt/tests/data/meshes/:

- two_shapes.serialized: Mitsuba's serialized format, version 4, written here from its
  documented layout (src/shapes/serialized.cpp of Mitsuba 3): shape 0 a tetrahedron with
  normals and UVs in single precision, shape 1 a quad with vertex colours in double
  precision, then the dictionary of shape offsets.
- two_shapes_v3.serialized: the same two shapes in version 3 (no names, 32-bit offsets).
- mitsuba_tetra.ply: the tetrahedron written by Mitsuba 3 itself (Mesh.write_ply), with a
  vertex_color and a face_weight attribute.

When Mitsuba 3 is installed (pip install mitsuba==3.9.1), it loads both serialized shapes
back and the script checks that it reads the numbers below; without it the serialized files
are still written and the PLY file is left as it is. The numbers are repeated in
crates/mcrt/tests/suite/mesh_serialized.rs, which reads these files; no test needs Python.
"""

import os
import struct
import sys
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "crates", "mcrt", "tests", "data", "meshes")

# shape 0: a tetrahedron, one normal and UV per vertex
TETRA_P = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
TETRA_N = [(-0.5, -0.5, -0.5), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
TETRA_UV = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.5)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
# shape 1: a quad in z = 2, with a colour per vertex
QUAD_P = [(-1.0, -1.0, 2.0), (1.0, -1.0, 2.0), (1.0, 1.0, 2.0), (-1.0, 1.0, 2.0)]
QUAD_C = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.25, 0.5, 0.75)]
QUAD_F = [(0, 1, 2), (0, 2, 3)]

HAS_NORMALS, HAS_UVS, HAS_COLORS = 0x0001, 0x0002, 0x0008
SINGLE, DOUBLE = 0x1000, 0x2000


def shape(version, flags, name, positions, faces, normals=None, uvs=None, colors=None):
    """One shape: the uncompressed header, then its zlib stream."""
    real = "d" if flags & DOUBLE else "f"
    body = struct.pack("<I", flags)
    if version == 4:
        body += name.encode("utf-8") + b"\0"
    body += struct.pack("<QQ", len(positions), len(faces))
    for arr in (positions, normals, uvs, colors):
        if arr is not None:
            for v in arr:
                body += struct.pack("<" + real * len(v), *v)
    for f in faces:
        body += struct.pack("<III", *f)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(body)


def serialized(version):
    shapes = [
        shape(version, HAS_NORMALS | HAS_UVS | SINGLE, "tetra", TETRA_P, TETRA_F, TETRA_N, TETRA_UV),
        shape(version, HAS_COLORS | DOUBLE, "quad", QUAD_P, QUAD_F, colors=QUAD_C),
    ]
    data, offsets = b"", []
    for s in shapes:
        offsets.append(len(data))
        data += s
    entry = "<Q" if version == 4 else "<I"
    for o in offsets:
        data += struct.pack(entry, o)
    return data + struct.pack("<I", len(shapes))


def check_with_mitsuba(path):
    import mitsuba as mi
    import numpy as np

    mi.set_variant("scalar_rgb")
    for index, (p, f) in enumerate([(TETRA_P, TETRA_F), (QUAD_P, QUAD_F)]):
        m = mi.load_dict({"type": "serialized", "filename": path, "shape_index": index})
        params = mi.traverse(m)
        got_p = np.array(params["vertex_positions"]).reshape(-1, 3)
        got_f = np.array(params["faces"]).reshape(-1, 3)
        assert np.allclose(got_p, p), (index, got_p)
        assert (got_f == np.array(f)).all(), (index, got_f)
        if index == 0:
            n = np.array(TETRA_N) / np.linalg.norm(TETRA_N, axis=1, keepdims=True)
            assert np.allclose(np.array(params["vertex_normals"]).reshape(-1, 3), n)
            assert np.allclose(np.array(params["vertex_texcoords"]).reshape(-1, 2), TETRA_UV)
    print(f"mitsuba {mi.__version__} reads {os.path.basename(path)} as written")


def write_ply_with_mitsuba(path):
    import mitsuba as mi
    import numpy as np

    mi.set_variant("scalar_rgb")
    m = mi.Mesh("tetra", len(TETRA_P), len(TETRA_F), has_vertex_normals=True, has_vertex_texcoords=True)
    params = mi.traverse(m)
    params["vertex_positions"] = np.ravel(TETRA_P)
    params["vertex_normals"] = np.ravel(TETRA_N)
    params["vertex_texcoords"] = np.ravel(TETRA_UV)
    params["faces"] = np.ravel(TETRA_F).astype(np.uint32)
    params.update()
    m.add_attribute("vertex_color", 3, np.ravel(QUAD_C))
    m.add_attribute("face_weight", 1, [0.5, 1.5, 2.5, 3.5])
    m.write_ply(path)
    print(f"mitsuba {mi.__version__} wrote {os.path.basename(path)}")


def main():
    os.makedirs(OUT, exist_ok=True)
    for version, name in [(4, "two_shapes.serialized"), (3, "two_shapes_v3.serialized")]:
        path = os.path.join(OUT, name)
        with open(path, "wb") as f:
            f.write(serialized(version))
        print(f"wrote {path}")
    try:
        import mitsuba  # noqa: F401
    except ImportError:
        print("mitsuba is not installed: the files are not checked, mitsuba_tetra.ply is not written", file=sys.stderr)
        return
    for name in ["two_shapes.serialized", "two_shapes_v3.serialized"]:
        check_with_mitsuba(os.path.join(OUT, name))
    write_ply_with_mitsuba(os.path.join(OUT, "mitsuba_tetra.ply"))


if __name__ == "__main__":
    main()
