#!/usr/bin/env python3
"""Render a Mitsuba 3 XML scene for a given time, to compare Mitsuba with mcrt at equal time.

    python3 scripts/mitsuba/equal_time.py SCENE.xml --seconds 10 --sampler stratified \\
        [--threads 2] [-D name=value ...] [--seed S] -o out.exr
    python3 scripts/mitsuba/equal_time.py SCENE.xml --spp 64 --sampler independent -o out.exr

The scene is loaded with Mitsuba 3 (variant llvm_ad_rgb, else scalar_rgb) with its sensor's
sampler replaced by the one asked for: a copy of the XML, in which every <sampler> of a
<sensor> is swapped for <sampler type="SAMPLER"> with the sample count as a parameter, is
written to a temporary folder and loaded with the original folder first on Mitsuba's file
resolver, so <include>s and relative mesh paths resolve as from the original. (A sensor
defined in an included file keeps its own sampler.) -D values are passed as Mitsuba's
parameters ($name).

Sample counts. Mitsuba 3.9.1's samplers round the count they are given up (read back with
Sampler.sample_count()):
    independent  any count
    stratified   the next square, k^2
    multijitter  r * ceil(n / r) with r = floor(sqrt(n))  (5 -> 6, 10 -> 12, 50 -> 56)
    ldsampler    the next power of 4, at least 4           (5 -> 16, 17 -> 64, 100 -> 256)
    orthogonal   the next square of a prime, at least 4    (10 -> 25, 50 -> 121)
The spp reported is always the one read back from the loaded scene's sampler.

Equal time, at warm speed. With the LLVM variant the first render of a kernel includes its
JIT compilation (a second or more, and largely independent of the sample count), which a
render that runs for long, or a renderer without a JIT such as mcrt, does not pay again: it
is kept out of the timing. So the script
  1. renders at a small count twice and times the second (warm) render; when that render is
     short against the budget it probes once more at a count predicted to take about a fifth
     of the budget, and fits time = overhead + spp / speed through the two warm timings;
  2. picks the LARGEST allowed count of the sampler whose predicted warm time is at most
     --seconds (at least the sampler's smallest count);
  3. renders at that count once to compile its kernel (the kernel depends on the count),
     reported as jit_seconds, then renders again with another seed, times it (seconds) and
     writes that image.
--spp N skips steps 1 and 2 (N is rounded as the sampler rounds it).

Threads. --threads N calls drjit.set_thread_count(N), the pool the LLVM backend renders
with (and Mitsuba's scalar variant too): the calling thread counts as one, so N = 1 renders
on the main thread alone (on cbox at res 64 about half the speed of N = 2 on two cores).

Output: the image as an EXR (RGB, float32) and one JSON line on stdout with the scene, the
sampler, the spp used, seconds (the wall time of the timed warm render), jit_seconds (the
first render at that count), samples_per_second (width * height * spp / seconds), and the
rest of the set-up.

To compare with mcrt at the same time and against a reference:

    python3 scripts/mitsuba/equal_time.py scene.xml --seconds 10 --sampler independent \\
        --threads 2 -o mitsuba.exr
    mcrt render scene.xml --time 10 --threads 2 -o mcrt.exr
    mcrt compare mitsuba.exr reference.exr
    mcrt compare mcrt.exr reference.exr

(mcrt's --time also renders whole passes; compare relMSE or MSE at the same wall time, and
spp against samples_per_second.)
"""

import argparse
import json
import math
import os
import re
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

SAMPLERS = ("independent", "stratified", "multijitter", "ldsampler", "orthogonal")
SPP_PARAM = "equal_time_spp"


def is_prime(p):
    if p < 2:
        return False
    k = 2
    while k * k <= p:
        if p % k == 0:
            return False
        k += 1
    return True


def rounded(sampler, n):
    """The count Mitsuba's `sampler` uses when given `n` (n >= 1)."""
    n = max(1, int(n))
    if sampler == "independent":
        return n
    if sampler == "stratified":
        k = math.isqrt(n)
        return n if k * k == n else (k + 1) ** 2
    if sampler == "multijitter":
        r = math.isqrt(n)
        return r * -(-n // r)
    if sampler == "ldsampler":
        c = 4
        while c < n:
            c *= 4
        return c
    if sampler == "orthogonal":
        p = max(2, math.isqrt(n))
        if p * p < n:
            p += 1
        while not is_prime(p):
            p += 1
        return p * p
    raise ValueError(sampler)


def largest_allowed(sampler, limit):
    """The largest count of `sampler` not above `limit`, or its smallest count if none is."""
    smallest = rounded(sampler, 1)
    limit = int(limit)
    if limit < smallest:
        return smallest
    if sampler == "independent":
        return limit
    if sampler == "stratified":
        return math.isqrt(limit) ** 2
    if sampler == "ldsampler":
        c = 4
        while c * 4 <= limit:
            c *= 4
        return c
    if sampler == "orthogonal":
        p = math.isqrt(limit)
        while not is_prime(p):
            p -= 1
        return p * p
    # multijitter: the allowed counts are r * c with r = floor(sqrt(r * c)); walk down
    n = limit
    while rounded(sampler, n) > limit:
        n -= 1
    return rounded(sampler, n)


def scene_copy(path, sampler, folder):
    """Write the scene with its sensors' samplers replaced into `folder`; return its path."""
    tree = ET.parse(path)
    root = tree.getroot()
    sensors = [e for e in root.iter("sensor")]
    if not sensors:
        sys.exit(f"{path}: no <sensor> in the file (a sensor in an included file is not handled)")
    for s in sensors:
        for old in [c for c in s if c.tag == "sampler"]:
            s.remove(old)
        new = ET.SubElement(s, "sampler", {"type": sampler})
        ET.SubElement(new, "integer", {"name": "sample_count", "value": "$" + SPP_PARAM})
    out = os.path.join(folder, os.path.basename(path))
    tree.write(out, encoding="utf-8", xml_declaration=True)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene", help="a Mitsuba 3 XML scene")
    ap.add_argument("--seconds", type=float, help="the time budget of the timed (warm) render")
    ap.add_argument("--spp", type=int, help="render at this count (rounded as the sampler rounds it) instead")
    ap.add_argument("--sampler", choices=SAMPLERS, default="independent")
    ap.add_argument("--threads", type=int, default=0, help="worker threads (default: Mitsuba's, one per core)")
    ap.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME=VALUE", help="a scene parameter ($NAME)")
    ap.add_argument("--seed", type=int, default=0, help="the seed of the written render")
    ap.add_argument("--variant", help="Mitsuba variant (default: llvm_ad_rgb, else scalar_rgb)")
    ap.add_argument("-o", "--output", required=True, help="the EXR to write")
    a = ap.parse_args()
    if (a.seconds is None) == (a.spp is None):
        ap.error("give --seconds or --spp")
    if a.seconds is not None and a.seconds <= 0:
        ap.error("--seconds must be positive")
    params = {}
    for d in a.defines:
        name, eq, value = d.partition("=")
        if not eq or not name:
            ap.error(f"-D {d}: expected NAME=VALUE")
        params[name] = value

    import mitsuba as mi
    import drjit as dr
    import numpy as np

    variants = [a.variant] if a.variant else ["llvm_ad_rgb", "scalar_rgb"]
    for v in variants:
        try:
            mi.set_variant(v)
            break
        except Exception as e:  # the variant is not built, or LLVM is missing
            print(f"variant {v} unavailable: {e}", file=sys.stderr)
    else:
        sys.exit("no usable Mitsuba variant")
    variant = mi.variant()
    mi.set_log_level(mi.LogLevel.Warn)
    default_threads = dr.thread_count()
    if a.threads > 0:
        dr.set_thread_count(a.threads)

    scene_path = os.path.abspath(a.scene)
    folder = os.path.dirname(scene_path)
    mi.file_resolver().prepend(folder)
    tmp = tempfile.TemporaryDirectory(prefix="equal_time_")
    copy = scene_copy(scene_path, a.sampler, tmp.name)

    def load(spp):
        try:
            scene = mi.load_file(copy, **params, **{SPP_PARAM: str(spp)})
        except RuntimeError as e:
            # a -D used only by the replaced sampler (say $spp) is now unused, which Mitsuba
            # refuses: leave such parameters out
            unused = re.findall(r"^\s*- \$(\w+)=", str(e), re.M)
            if "unused parameters" not in str(e) or not unused or SPP_PARAM in unused:
                raise
            for name in unused:
                if params.pop(name, None) is not None:
                    print(f"-D {name}: not used once the sampler is replaced; left out", file=sys.stderr)
            scene = mi.load_file(copy, **params, **{SPP_PARAM: str(spp)})
        sensor = scene.sensors()[0]
        return scene, sensor.sampler().sample_count()

    def timed(scene, seed):
        t = time.perf_counter()
        img = mi.render(scene, seed=seed)
        arr = np.array(img)  # waits for the render to finish
        return time.perf_counter() - t, arr

    probes = []
    if a.spp is not None:
        spp = rounded(a.sampler, a.spp)
        predicted = None
    else:
        # 1. the warm speed at a small count, and once more at a count of about a fifth of the
        # budget if the first render is too short to tell the speed from the overhead
        p = rounded(a.sampler, 4)
        scene, p = load(p)
        timed(scene, 1_000_001)
        t, _ = timed(scene, 1_000_002)
        probes.append((p, t))
        q = largest_allowed(a.sampler, p * 0.2 * a.seconds / max(t, 1e-6))
        if t < 0.05 * a.seconds and q >= 2 * p:
            scene, q = load(q)
            timed(scene, 1_000_003)
            tq, _ = timed(scene, 1_000_004)
            probes.append((q, tq))
        if len(probes) == 2:
            (n0, t0), (n1, t1) = probes
            per = max((t1 - t0) / (n1 - n0), 1e-9)
            overhead = max(t0 - per * n0, 0.0)
        else:
            per = probes[0][1] / probes[0][0]
            overhead = 0.0
        # 2. the largest allowed count predicted to fit in the budget
        spp = largest_allowed(a.sampler, max((a.seconds - overhead) / per, 1))
        predicted = overhead + per * spp

    # 3. compile the kernel of that count, then time a render of another seed
    scene, spp = load(spp)
    jit_seconds, _ = timed(scene, a.seed + 7_777_777)
    seconds, arr = timed(scene, a.seed)
    threads = dr.thread_count()
    # Bitmap.write hangs in Mitsuba 3.9.1 without worker threads (--threads 1): write with
    # the default pool
    dr.set_thread_count(default_threads)
    arr = np.ascontiguousarray(arr[..., :3], dtype=np.float32)
    mi.Bitmap(arr, mi.Bitmap.PixelFormat.RGB).write(a.output)
    height, width = arr.shape[:2]
    print(json.dumps({
        "scene": a.scene,
        "sampler": a.sampler,
        "spp": int(spp),
        "seconds": round(seconds, 4),
        "jit_seconds": round(jit_seconds, 4),
        "samples_per_second": round(width * height * spp / seconds, 1),
        "budget_seconds": a.seconds,
        "predicted_seconds": None if predicted is None else round(predicted, 4),
        "probes": [{"spp": int(n), "seconds": round(t, 4)} for n, t in probes],
        "width": width,
        "height": height,
        "threads": threads,
        "variant": variant,
        "seed": a.seed,
        "output": a.output,
    }))


if __name__ == "__main__":
    main()
