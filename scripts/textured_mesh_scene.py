#!/usr/bin/env python3
"""Writes the textured-mesh speed scene of docs/benchmarks.md ("A textured mesh") into a folder.

    python3 scripts/textured_mesh_scene.py OUT_DIR [--rings 224] [--segments 448]
    scripts/xml_speed_vs_mitsuba.sh OUT_DIR/scene.xml 64 3

The scene: a UV sphere of radius 1 centred at (0, 1, 0), `rings` x `segments` quads of two
triangles each (224 x 448: 200,704 triangles, 101,025 vertices), as a binary little-endian
PLY with vertex normals and texture coordinates (u around the axis, v from 1 at the top to
0 at the bottom); a 16 x 12 tile texture (`tiles.png`) repeated 8 x 4 times on it; a
checkerboard floor; a constant sky; the path tracer at max_depth 8, 256 x 256, independent
sampler. Only the Python standard library is needed.
"""
import argparse
import math
import os
import struct
import zlib

SCENE = """<scene version="3.0.0">
    <default name="spp" value="16"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 1.6, 4.2" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="256"/><integer name="height" value="256"/><rfilter type="box"/></film>
    </sensor>
    <shape type="ply"><string name="filename" value="uvsphere.ply"/>
        <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="tiles.png"/>
            <transform name="to_uv"><scale x="8" y="4"/></transform></texture></bsdf></shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="10"/></transform>
        <bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><transform name="to_uv"><scale x="20" y="20"/></transform></texture></bsdf>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
"""


def write_sphere(path, rings, segments):
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {(rings + 1) * (segments + 1)}\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property float u\nproperty float v\n"
        f"element face {2 * rings * segments}\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    vertex = struct.Struct("<8f")
    face = struct.Struct("<B3i")
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        for i in range(rings + 1):
            theta = math.pi * i / rings
            st, ct = math.sin(theta), math.cos(theta)
            for j in range(segments + 1):
                phi = 2.0 * math.pi * j / segments
                n = (st * math.cos(phi), ct, st * math.sin(phi))
                f.write(vertex.pack(n[0], 1.0 + n[1], n[2], n[0], n[1], n[2], j / segments, 1.0 - i / rings))
        row = segments + 1
        for i in range(rings):
            for j in range(segments):
                a = i * row + j
                b, c = a + 1, a + row
                f.write(face.pack(3, a, c, b))
                f.write(face.pack(3, b, c, c + 1))


def write_tiles(path, width=16, height=12):
    """RGB tiles: light squares with dark grout, two colours in a checker."""
    rows = []
    for y in range(height):
        row = bytearray([0])  # filter type: none
        for x in range(width):
            grout = x % 8 == 0 or y % 6 == 0
            if grout:
                rgb = (40, 38, 36)
            elif (x // 8 + y // 6) % 2 == 0:
                rgb = (200, 170, 120)
            else:
                rgb = (90, 120, 160)
            row += bytes(rgb)
        rows.append(bytes(row))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(b"".join(rows), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--rings", type=int, default=224)
    ap.add_argument("--segments", type=int, default=448)
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    write_sphere(os.path.join(a.out_dir, "uvsphere.ply"), a.rings, a.segments)
    write_tiles(os.path.join(a.out_dir, "tiles.png"))
    with open(os.path.join(a.out_dir, "scene.xml"), "w") as f:
        f.write(SCENE)
    print(f"{a.out_dir}: {2 * a.rings * a.segments} triangles, scene.xml, uvsphere.ply, tiles.png")


if __name__ == "__main__":
    main()
