#!/usr/bin/env python3
"""Writes the Cornell box of `scenes/cornell.toml` made of triangle meshes into a folder.

    python3 scripts/cornell_mesh_scene.py OUT_DIR
    scripts/xml_speed_vs_mitsuba.sh OUT_DIR/cornell-mesh.xml 128 3
    mcrt render OUT_DIR/cornell-mesh.toml

The same box, light, boxes, materials, camera and path tracer as the built-in `cornell`
(Mitsuba 3's `mi.cornell_box()`), but every rectangle is an OBJ of two triangles and every
cube an OBJ of twelve, as scenes from other tools hold them: a Mitsuba XML file
(`cornell-mesh.xml`) and mcrt's TOML (`cornell-mesh.toml`), with the eight OBJ files beside
them. docs/benchmarks.md compares the speed of the two forms. Only the Python standard
library is needed.
"""
import argparse
import math
import os

WHITE = (0.885809, 0.698859, 0.666422)
GREEN = (0.105421, 0.37798, 0.076425)
RED = (0.570068, 0.0430135, 0.0443706)
RADIANCE = (18.387, 13.9873, 6.75357)


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def translate(t):
    m = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    for i in range(3):
        m[i][3] = t[i]
    return m


def scale(s):
    m = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    for i in range(3):
        m[i][i] = s[i]
    return m


def rotate(axis, degrees):
    """Rotation by `degrees` about the unit `axis` (right-handed, as Mitsuba's)."""
    n = math.sqrt(sum(a * a for a in axis))
    x, y, z = (a / n for a in axis)
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    r = [[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
         [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
         [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]]
    return [r[0] + [0.0], r[1] + [0.0], r[2] + [0.0], [0.0, 0.0, 0.0, 1.0]]


def apply(m, p):
    return tuple(sum(m[i][k] * p[k] for k in range(3)) + m[i][3] for i in range(3))


def chain(*ms):
    out = ms[0]
    for m in ms[1:]:
        out = matmul(out, m)
    return out


# (name, material, transform, kind): the shapes of scenes/cornell.toml in its order
SHAPES = [
    ("light", "white", chain(translate((0, 0.99, 0.01)), rotate((1, 0, 0), 90), scale((0.23, 0.19, 0.19))), "rectangle"),
    ("floor", "white", chain(translate((0, -1, 0)), rotate((1, 0, 0), -90)), "rectangle"),
    ("ceiling", "white", chain(translate((0, 1, 0)), rotate((1, 0, 0), 90)), "rectangle"),
    ("back", "white", translate((0, 0, -1)), "rectangle"),
    ("green-wall", "green", chain(translate((1, 0, 0)), rotate((0, 1, 0), -90)), "rectangle"),
    ("red-wall", "red", chain(translate((-1, 0, 0)), rotate((0, 1, 0), 90)), "rectangle"),
    ("small-box", "white", chain(translate((0.335, -0.7, 0.38)), rotate((0, 1, 0), -17), scale((0.3, 0.3, 0.3))), "cube"),
    ("large-box", "white", chain(translate((-0.33, -0.4, -0.28)), rotate((0, 1, 0), 18.25), scale((0.3, 0.61, 0.3))), "cube"),
]


def rectangle(m):
    """The local square [-1, 1]^2 at z = 0, front side +z (counter-clockwise seen from +z)."""
    corners = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
    return [apply(m, c) for c in corners], [(0, 1, 2), (0, 2, 3)]


def cube(m):
    """The local cube [-1, 1]^3, each face two triangles facing out."""
    verts, faces = [], []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for sign in (-1, 1):
            base = len(verts)
            for a, b in [(-1, -1), (1, -1), (1, 1), (-1, 1)]:
                p = [0, 0, 0]
                p[axis], p[u], p[v] = sign, a, b
                verts.append(apply(m, p))
            if sign > 0:
                faces += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
            else:
                faces += [(base, base + 2, base + 1), (base, base + 3, base + 2)]
    return verts, faces


def rgb(c):
    return ", ".join(repr(x) for x in c)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for name, _, m, kind in SHAPES:
        verts, faces = (rectangle if kind == "rectangle" else cube)(m)
        with open(os.path.join(a.out, name + ".obj"), "w") as f:
            f.writelines("v %.7f %.7f %.7f\n" % p for p in verts)
            f.writelines("f %d %d %d\n" % (i + 1, j + 1, k + 1) for i, j, k in faces)
    materials = {"white": WHITE, "green": GREEN, "red": RED}
    xml = ['<scene version="3.0.0">',
           '    <default name="spp" value="256"/>',
           '    <integrator type="path"><integer name="max_depth" value="8"/><integer name="rr_depth" value="5"/></integrator>',
           '    <sensor type="perspective">',
           '        <float name="fov" value="39.3077"/><string name="fov_axis" value="smaller"/>',
           '        <float name="near_clip" value="0.001"/><float name="far_clip" value="100"/>',
           '        <transform name="to_world"><lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/></transform>',
           '        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>',
           '        <film type="hdrfilm"><integer name="width" value="256"/><integer name="height" value="256"/><rfilter type="box"/></film>',
           '    </sensor>']
    xml += ['    <bsdf type="diffuse" id="%s"><rgb name="reflectance" value="%s"/></bsdf>' % (k, rgb(c)) for k, c in materials.items()]
    toml = ['name = "cornell-mesh"', '',
            '[camera]', 'origin = [0.0, 0.0, 3.9]', 'target = [0.0, 0.0, 0.0]', 'up = [0.0, 1.0, 0.0]',
            'fov = 39.3077', 'fov_axis = "smaller"', 'near_clip = 0.001', 'far_clip = 100.0', '',
            '[film]', 'width = 256', 'height = 256', 'filter = "box"', '',
            '[sampler]', 'type = "independent"', 'spp = 256', '',
            '[integrator]', 'type = "path"', 'max_depth = 8', 'rr_depth = 5', '']
    for k, c in materials.items():
        toml += ['[materials.%s]' % k, 'type = "diffuse"', 'reflectance = [%s]' % rgb(c), '']
    for name, material, _, _ in SHAPES:
        emitter = name == "light"
        xml.append('    <shape type="obj"><string name="filename" value="%s.obj"/><ref id="%s"/>%s</shape>' % (
            name, material, '<emitter type="area"><rgb name="radiance" value="%s"/></emitter>' % rgb(RADIANCE) if emitter else ""))
        toml += ['[[shapes]]', 'name = "%s"' % name, 'type = "obj"', 'file = "%s.obj"' % name, 'material = "%s"' % material]
        if emitter:
            toml.append('emitter = { radiance = [%s] }' % rgb(RADIANCE))
        toml.append('')
    xml.append('</scene>')
    with open(os.path.join(a.out, "cornell-mesh.xml"), "w") as f:
        f.write("\n".join(xml) + "\n")
    with open(os.path.join(a.out, "cornell-mesh.toml"), "w") as f:
        f.write("\n".join(toml))


if __name__ == "__main__":
    main()
