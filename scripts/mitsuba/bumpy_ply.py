"""Writes crates/mcrt/tests/data/mitsuba/bumpy.ply: a bumpy sphere of 40 x 20 segments
(1,520 triangles) as a binary big-endian PLY with positions and UVs and no normals (so that
Mitsuba and mcrt both compute smooth vertex normals), for the XML test scene meshes.xml."""
import math, os, struct

nu, nv = 40, 20
verts = []
for j in range(nv + 1):
    th = math.pi * j / nv
    for i in range(nu + 1):
        ph = 2 * math.pi * i / nu
        r = 1 + 0.08 * math.sin(5 * ph) * math.sin(4 * th)
        verts.append((r * math.sin(th) * math.cos(ph), r * math.cos(th), r * math.sin(th) * math.sin(ph), i / nu, j / nv))
faces = []
for j in range(nv):
    for i in range(nu):
        a = j * (nu + 1) + i
        b, c = a + 1, a + nu + 1
        d = c + 1
        if j > 0:
            faces.append((a, b, c))
        if j < nv - 1:
            faces.append((b, d, c))
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "crates", "mcrt", "tests", "data", "mitsuba", "bumpy.ply")
with open(out, "wb") as f:
    f.write(b"ply\nformat binary_big_endian 1.0\ncomment a bumpy sphere (scripts/mitsuba/bumpy_ply.py)\n")
    f.write(f"element vertex {len(verts)}\n".encode())
    f.write(b"property float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\n")
    f.write(f"element face {len(faces)}\n".encode())
    f.write(b"property list uchar int vertex_indices\nend_header\n")
    for v in verts:
        f.write(struct.pack(">5f", *v))
    for t in faces:
        f.write(struct.pack(">B3i", 3, *t))
print(out, len(verts), "vertices", len(faces), "triangles")
