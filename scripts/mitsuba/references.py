"""Mitsuba 3's references for the XML scenes in crates/mcrt/tests/data/mitsuba/.

For each SCENE.xml, renders the file unchanged with Mitsuba 3 (variant llvm_ad_rgb, or
scalar_rgb where LLVM is missing) in PASSES independent passes of SPP samples per pixel
(seeds 0, 1, ...), and writes SCENE.ref.exr: the per-pixel mean over all PASSES x SPP
samples (R, G, B) and the per-sample variance (var.R, var.G, var.B), estimated from the
spread of the pass means: var = SPP * s^2(pass means). The total sample count is in
SCENE.ref.json. The test suite (crates/mcrt/tests/suite/mitsuba_scenes.rs) renders each
scene with mcrt and applies the per-pixel z-test to these.

Why passes rather than Mitsuba's `moment` integrator: in the RGB variants `moment` reports
its second moments per XYZ channel, and the variance of an RGB channel, a mix of X, Y and Z,
needs their cross moments too.

    pip install mitsuba numpy            # (llvm_ad_rgb needs libllvm: apt install libllvm19)
    python3 scripts/mitsuba/references.py [SCENE.xml ...] [--passes 256] [--spp 64]
"""
import argparse, glob, json, os, sys, time
import numpy as np
import mitsuba as mi

ap = argparse.ArgumentParser()
ap.add_argument("scenes", nargs="*")
ap.add_argument("--passes", type=int, default=256)
ap.add_argument("--spp", type=int, default=64)
args = ap.parse_args()

try:
    mi.set_variant("llvm_ad_rgb")
except Exception:
    mi.set_variant("scalar_rgb")

here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "crates", "mcrt", "tests", "data", "mitsuba")
scenes = args.scenes or sorted(glob.glob(os.path.join(here, "*.xml")))
for path in scenes:
    t0 = time.time()
    scene = mi.load_file(path)
    s1 = s2 = None
    for k in range(args.passes):
        img = np.array(mi.render(scene, spp=args.spp, seed=k), dtype=np.float64)[:, :, :3]
        s1 = img if s1 is None else s1 + img
        s2 = img * img if s2 is None else s2 + img * img
    n = args.passes
    mean = s1 / n
    var_of_pass = np.maximum(s2 / n - mean * mean, 0.0) * n / (n - 1)
    var = var_of_pass * args.spp
    out = np.concatenate([mean, var], axis=2).astype(np.float32)
    base = path[:-4]
    mi.Bitmap(out, channel_names=["R", "G", "B", "var.R", "var.G", "var.B"]).write(base + ".ref.exr")
    with open(base + ".ref.json", "w") as f:
        json.dump({"spp": n * args.spp, "passes": n, "variant": mi.variant(), "mitsuba": mi.__version__}, f, indent=1)
        f.write("\n")
    print(f"{os.path.basename(path)}: {n} x {args.spp} spp in {time.time() - t0:.1f} s", flush=True)
