"""Reference tables of Mitsuba 3's BSDFs in crates/mcrt/tests/data/mitsuba/bsdf/.

For every configuration below (a name and one Mitsuba 3 `<bsdf>` element), loads the BSDF
with Mitsuba (variant scalar_rgb; the element is given to mi.load_string with
version="3.0.0" added to its outer tag) and writes, in the local shading frame (normal +z,
tangents s = +x and t = +y, so alpha_u acts along x and alpha_v along y):

- NAME.bin: ROWS x 11 little-endian float32 values, one row per direction pair:
  wi.x wi.y wi.z wo.x wo.y wo.z eval.r eval.g eval.b pdf 0, where wi points towards the
  viewer and wo towards the light (Mitsuba's names), eval is `bsdf.eval` (it INCLUDES the
  factor |cos theta_wo|) and pdf is `bsdf.pdf` (solid angle), both with the default
  BSDFContext. Rows 0..79 have wi above the surface and wo within 0.3 rad of the mirror
  direction (-wi.x, -wi.y, wi.z); rows 80..799 have wi uniform on the upper hemisphere and
  wo uniform on the sphere; rows 800..819 have wi below the surface and wo near its mirror
  direction; rows 820..999 have wi uniform on the lower hemisphere and wo on the sphere.
  No direction has |cos theta| < 1e-3.
- NAME.samples.bin: SAMPLES x 12 little-endian float32 values, one row per call of
  `bs, weight = bsdf.sample(ctx, si, sample1, sample2)` with wi uniform on the upper
  hemisphere: wi.x wi.y wi.z sample1 sample2.x sample2.y bs.wo.x bs.wo.y bs.wo.z bs.pdf
  weight.r 0, with zeros for wo, pdf and weight where the sample failed.
- index.toml: the configurations, their XML, the seeds, row counts and column names.

The random numbers come from numpy's default_rng seeded with zlib.crc32 of the name (and
of NAME + ".samples" for the sampling table), so the output only changes with the list,
the counts or Mitsuba itself. Before writing, the script checks the frame conventions on a
diffuse and an anisotropic rough conductor BSDF.

    pip install mitsuba numpy
    python3 scripts/mitsuba/bsdf_tables.py [--rows 1000] [--samples 256] [--out DIR]
"""
import argparse, math, os, zlib
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_rgb")


def rgb(name, r, g, b):
    return f'<rgb name="{name}" value="{r} {g} {b}"/>'


def flt(name, v):
    return f'<float name="{name}" value="{v}"/>'


def txt(name, v):
    return f'<string name="{name}" value="{v}"/>'


def boolean(name, v):
    return f'<boolean name="{name}" value="{"true" if v else "false"}"/>'


def bsdf(kind, *children):
    if not children:
        return f'<bsdf type="{kind}"/>'
    return f'<bsdf type="{kind}">' + "".join(children) + "</bsdf>"


def ggx(alpha):
    return txt("distribution", "ggx") + flt("alpha", alpha)


def beckmann(alpha):
    return txt("distribution", "beckmann") + flt("alpha", alpha)


CONFIGS = [
    ("diffuse", bsdf("diffuse", rgb("reflectance", 0.2, 0.5, 0.8))),
    # smooth conductors (delta: eval and pdf are 0)
    ("conductor_none", bsdf("conductor")),
    ("conductor_au", bsdf("conductor", txt("material", "Au"))),
    ("conductor_eta_k", bsdf("conductor", rgb("eta", 0.2, 0.9, 1.1), rgb("k", 3.9, 2.4, 2.1),
                             flt("specular_reflectance", 0.9))),
    # rough conductors
    ("roughconductor_ggx_none", bsdf("roughconductor", ggx(0.3), txt("material", "none"))),
    ("roughconductor_ggx_cu", bsdf("roughconductor", ggx(0.2), txt("material", "Cu"))),
    ("roughconductor_beckmann_al", bsdf("roughconductor", beckmann(0.25), txt("material", "Al"))),
    ("roughconductor_default", bsdf("roughconductor")),
    ("roughconductor_ggx_aniso", bsdf("roughconductor", txt("distribution", "ggx"), flt("alpha_u", 0.05),
                                      flt("alpha_v", 0.4), txt("material", "Ag"))),
    ("roughconductor_beckmann_aniso", bsdf("roughconductor", txt("distribution", "beckmann"), flt("alpha_u", 0.4),
                                           flt("alpha_v", 0.1), txt("material", "Au"))),
    ("roughconductor_ggx_novis", bsdf("roughconductor", ggx(0.3), boolean("sample_visible", False),
                                      txt("material", "Cr"))),
    ("roughconductor_beckmann_novis", bsdf("roughconductor", beckmann(0.3), boolean("sample_visible", False),
                                           txt("material", "none"))),
    # smooth dielectrics (delta)
    ("dielectric_default", bsdf("dielectric")),
    ("dielectric_water_named", bsdf("dielectric", txt("int_ior", "water"), txt("ext_ior", "air"))),
    ("thindielectric_default", bsdf("thindielectric")),
    ("thindielectric_diamond", bsdf("thindielectric", txt("int_ior", "diamond"))),
    # rough dielectrics
    ("roughdielectric_ggx", bsdf("roughdielectric", ggx(0.2), flt("int_ior", 1.5), flt("ext_ior", 1.0))),
    ("roughdielectric_beckmann", bsdf("roughdielectric", beckmann(0.35), txt("int_ior", "bk7"),
                                      txt("ext_ior", "air"))),
    ("roughdielectric_default", bsdf("roughdielectric")),
    ("roughdielectric_ggx_inv", bsdf("roughdielectric", ggx(0.3), flt("int_ior", 1.0), flt("ext_ior", 1.33))),
    ("roughdielectric_ggx_aniso", bsdf("roughdielectric", txt("distribution", "ggx"), flt("alpha_u", 0.1),
                                       flt("alpha_v", 0.3))),
    ("roughdielectric_ggx_novis", bsdf("roughdielectric", ggx(0.2), boolean("sample_visible", False))),
    # plastics (the specular coating of `plastic` is a delta)
    ("plastic_default", bsdf("plastic")),
    ("plastic_red", bsdf("plastic", rgb("diffuse_reflectance", 0.8, 0.1, 0.1), flt("int_ior", 1.6))),
    ("plastic_nonlinear", bsdf("plastic", rgb("diffuse_reflectance", 0.8, 0.6, 0.2), boolean("nonlinear", True))),
    ("plastic_specular", bsdf("plastic", flt("specular_reflectance", 0.5), flt("diffuse_reflectance", 0.3))),
    ("roughplastic_default", bsdf("roughplastic")),
    ("roughplastic_ggx", bsdf("roughplastic", ggx(0.2), rgb("diffuse_reflectance", 0.1, 0.3, 0.7))),
    ("roughplastic_beckmann_nonlinear", bsdf("roughplastic", beckmann(0.3), boolean("nonlinear", True),
                                             flt("diffuse_reflectance", 0.6))),
    ("roughplastic_ggx_rough", bsdf("roughplastic", ggx(0.6))),
    # combinations
    ("twosided_diffuse", bsdf("twosided", bsdf("diffuse", flt("reflectance", 0.6)))),
    ("twosided_roughconductor", bsdf("twosided", bsdf("roughconductor", ggx(0.3), txt("material", "Au")))),
    ("blend_diffuse_conductor", bsdf("blendbsdf", flt("weight", 0.3), bsdf("diffuse", flt("reflectance", 0.8)),
                                     bsdf("roughconductor", ggx(0.2), txt("material", "none")))),
    ("mask_diffuse", bsdf("mask", flt("opacity", 0.4), bsdf("diffuse", flt("reflectance", 0.5)))),
    ("null", bsdf("null")),
    # principled
    ("principled_default", bsdf("principled")),
    ("principled_metal", bsdf("principled", rgb("base_color", 0.9, 0.6, 0.3), flt("metallic", 0.8),
                              flt("roughness", 0.3))),
    ("principled_plastic", bsdf("principled", rgb("base_color", 0.2, 0.4, 0.8), flt("roughness", 0.5),
                                flt("specular", 0.5), flt("clearcoat", 0.6), flt("clearcoat_gloss", 0.7))),
    ("principled_sheen", bsdf("principled", flt("sheen", 0.8), flt("sheen_tint", 0.5), flt("roughness", 0.7),
                              rgb("base_color", 0.7, 0.2, 0.2))),
    ("principled_aniso", bsdf("principled", flt("anisotropic", 0.6), flt("roughness", 0.4), flt("metallic", 1.0))),
    ("principled_glass", bsdf("principled", flt("spec_trans", 0.9), flt("roughness", 0.2), flt("eta", 1.5))),
    ("principledthin_default", bsdf("principledthin")),
    ("principledthin_diffuse", bsdf("principledthin", flt("diff_trans", 0.5), flt("roughness", 0.4),
                                    flt("base_color", 0.7))),
]

COLUMNS = ["wi_x", "wi_y", "wi_z", "wo_x", "wo_y", "wo_z", "eval_r", "eval_g", "eval_b", "pdf", "zero"]
SAMPLE_COLUMNS = ["wi_x", "wi_y", "wi_z", "sample1", "sample2_x", "sample2_y",
                  "wo_x", "wo_y", "wo_z", "pdf", "weight_r", "zero"]
MIN_COS = 1e-3
NEAR_FRACTION = 0.1   # of the rows, with wo near the mirror direction of wi
UPPER_FRACTION = 0.8  # of the rows, with wi above the surface
MAX_TILT = 0.3        # radians, of wo away from the mirror direction


def load(xml):
    assert xml.startswith("<bsdf ")
    return mi.load_string('<bsdf version="3.0.0" ' + xml[len("<bsdf "):])


def interaction(wi):
    si = mi.SurfaceInteraction3f()
    si.p = mi.Point3f(0, 0, 0)
    si.t = 1.0
    si.n = mi.Normal3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(mi.Vector3f(0, 0, 1))
    si.uv = mi.Point2f(0.3, 0.6)
    si.dp_du = mi.Vector3f(1, 0, 0)
    si.dp_dv = mi.Vector3f(0, 1, 0)
    si.wi = mi.Vector3f(float(wi[0]), float(wi[1]), float(wi[2]))
    return si


def vec(v):
    return mi.Vector3f(float(v[0]), float(v[1]), float(v[2]))


def sphere(rng):
    z = 1.0 - 2.0 * rng.random()
    phi = 2.0 * math.pi * rng.random()
    r = math.sqrt(max(0.0, 1.0 - z * z))
    return np.array([r * math.cos(phi), r * math.sin(phi), z])


def hemisphere(rng, sign):
    while True:
        d = sphere(rng)
        d[2] = sign * abs(d[2])
        if abs(d[2]) >= MIN_COS:
            return d


def tilted(rng, axis):
    """A direction at an angle of up to MAX_TILT from the unit vector axis."""
    while True:
        helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        s = np.cross(axis, helper)
        s /= np.linalg.norm(s)
        t = np.cross(axis, s)
        theta = MAX_TILT * rng.random()
        phi = 2.0 * math.pi * rng.random()
        d = math.cos(theta) * axis + math.sin(theta) * (math.cos(phi) * s + math.sin(phi) * t)
        d /= np.linalg.norm(d)
        if abs(d[2]) >= MIN_COS:
            return d


def direction_pairs(rng, rows):
    n_upper = int(round(rows * UPPER_FRACTION))
    n_near_upper = int(round(rows * NEAR_FRACTION * UPPER_FRACTION))
    n_near_lower = int(round(rows * NEAR_FRACTION)) - n_near_upper
    pairs = []
    for i in range(rows):
        upper = i < n_upper
        near = i < n_near_upper if upper else i - n_upper < n_near_lower
        wi = hemisphere(rng, 1.0 if upper else -1.0)
        if near:
            wo = tilted(rng, np.array([-wi[0], -wi[1], wi[2]]))
        else:
            while True:
                wo = sphere(rng)
                if abs(wo[2]) >= MIN_COS:
                    break
        pairs.append((wi, wo))
    return pairs


def eval_table(b, rng, rows):
    ctx = mi.BSDFContext()
    out = np.zeros((rows, len(COLUMNS)), dtype=np.float64)
    for i, (wi, wo) in enumerate(direction_pairs(rng, rows)):
        si = interaction(wi)
        v = b.eval(ctx, si, vec(wo))
        p = b.pdf(ctx, si, vec(wo))
        out[i, 0:3] = wi
        out[i, 3:6] = wo
        out[i, 6:9] = [v[0], v[1], v[2]]
        out[i, 9] = p
    return out


def sample_table(b, rng, samples):
    ctx = mi.BSDFContext()
    out = np.zeros((samples, len(SAMPLE_COLUMNS)), dtype=np.float64)
    for i in range(samples):
        wi = hemisphere(rng, 1.0)
        s1 = rng.random()
        s2 = (rng.random(), rng.random())
        out[i, 0:3] = wi
        out[i, 3] = s1
        out[i, 4:6] = s2
        bs, w = b.sample(ctx, interaction(wi), float(s1), mi.Point2f(float(s2[0]), float(s2[1])))
        if bs.pdf > 0 and (w[0] != 0 or w[1] != 0 or w[2] != 0):
            out[i, 6:9] = [bs.wo[0], bs.wo[1], bs.wo[2]]
            out[i, 9] = bs.pdf
            out[i, 10] = w[0]
    return out


def check_conventions():
    """Frame checks: the diffuse value, and the axis of an anisotropic lobe."""
    ctx = mi.BSDFContext()
    d = load(bsdf("diffuse", flt("reflectance", 0.5)))
    rng = np.random.default_rng(1)
    for _ in range(200):
        wi, wo = sphere(rng), sphere(rng)
        v = d.eval(ctx, interaction(wi), vec(wo))[0]
        want = 0.5 / math.pi * wo[2] if wi[2] > 0 and wo[2] > 0 else 0.0
        assert abs(v - want) < 1e-5, (wi, wo, v, want)
    # alpha_u = 0.05 along x, alpha_v = 0.5 along y: looking straight down, a light tilted
    # towards y (wide lobe) must see far more than one tilted towards x (narrow lobe).
    a = load(bsdf("roughconductor", txt("distribution", "ggx"), flt("alpha_u", 0.05), flt("alpha_v", 0.5),
                  txt("material", "none")))
    wi = np.array([0.0, 0.0, 1.0])
    t = 0.4
    along_x = a.eval(ctx, interaction(wi), vec([math.sin(t), 0.0, math.cos(t)]))[0]
    along_y = a.eval(ctx, interaction(wi), vec([0.0, math.sin(t), math.cos(t)]))[0]
    assert along_y > 100.0 * along_x, (along_x, along_y)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    default_out = os.path.join(here, "..", "..", "crates", "mcrt", "tests", "data", "mitsuba", "bsdf")
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", type=int, default=1000)
    ap.add_argument("--samples", type=int, default=256)
    ap.add_argument("--out", default=default_out)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    check_conventions()

    names = [n for n, _ in CONFIGS]
    assert len(set(names)) == len(names)
    index = [
        "# Reference values of Mitsuba 3's BSDFs, written by scripts/mitsuba/bsdf_tables.py",
        f"# with Mitsuba {mi.__version__}, variant {mi.variant()}; regenerate with",
        "#     python3 scripts/mitsuba/bsdf_tables.py",
        "# Local shading frame: normal +z, tangents s = +x (alpha_u), t = +y (alpha_v); uv = (0.3, 0.6).",
        "# wi points towards the viewer, wo towards the light (Mitsuba's names).",
        "# NAME.bin: `rows` x 11 little-endian float32; eval = bsdf.eval(ctx, si, wo) INCLUDES |cos theta_wo|,",
        "# pdf = bsdf.pdf(ctx, si, wo) per solid angle, ctx = mi.BSDFContext() (radiance mode, all lobes).",
        "# NAME.samples.bin: `samples` x 12 little-endian float32 from bs, weight = bsdf.sample(ctx, si, sample1,",
        "# sample2), wi above the surface; wo, pdf and weight_r are 0 where the sample failed.",
        "# Each xml is given to mi.load_string with version=\"3.0.0\" added to its outer <bsdf> tag.",
        "",
        f'mitsuba = "{mi.__version__}"',
        f'variant = "{mi.variant()}"',
        "",
    ]
    for name, xml in CONFIGS:
        b = load(xml)
        seed = zlib.crc32(name.encode())
        sample_seed = zlib.crc32((name + ".samples").encode())
        table = eval_table(b, np.random.default_rng(seed), args.rows)
        samples = sample_table(b, np.random.default_rng(sample_seed), args.samples)
        assert np.all(np.isfinite(table)) and np.all(np.isfinite(samples)), name
        table.astype("<f4").tofile(os.path.join(args.out, name + ".bin"))
        samples.astype("<f4").tofile(os.path.join(args.out, name + ".samples.bin"))
        assert "'''" not in xml
        index += [
            "[[config]]",
            f'name = "{name}"',
            f"xml = '''{xml}'''",
            f"seed = {seed}",
            f"rows = {args.rows}",
            "columns = [" + ", ".join(f'"{c}"' for c in COLUMNS) + "]",
            f"sample_seed = {sample_seed}",
            f"samples = {args.samples}",
            "sample_columns = [" + ", ".join(f'"{c}"' for c in SAMPLE_COLUMNS) + "]",
            "",
        ]
        ev = table[:, 6:9]
        nonzero = np.mean(np.any(ev != 0, axis=1))
        ok = np.mean(samples[:, 9] > 0)
        print(f"{name:32s} nonzero eval {nonzero:5.3f}  max eval {ev.max():10.4g}  "
              f"samples ok {ok:5.3f}", flush=True)
    with open(os.path.join(args.out, "index.toml"), "w") as f:
        f.write("\n".join(index))
    total = sum(os.path.getsize(os.path.join(args.out, f)) for f in os.listdir(args.out))
    print(f"{len(CONFIGS)} configurations, {total / 1e6:.2f} MB in {os.path.normpath(args.out)}")
    assert total < 3e6


if __name__ == "__main__":
    main()
