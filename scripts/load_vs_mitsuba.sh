#!/usr/bin/env bash
# Loading a big mesh scene, mcrt beside Mitsuba 3, in one run on one machine.
#
#   scripts/load_vs_mitsuba.sh [OUT_DIR]
#
# Needs python3 with numpy and mitsuba==3.9.1 (llvm_ad_rgb needs libllvm19). Writes once, for
# N triangles (N from SIZE, default 1000000), OUT_DIR/bumpy-N.ply (binary little-endian:
# float positions, vertex normals and texture coordinates; faces of 3 int indices) and
# OUT_DIR/bumpy-N.obj (the same positions with `vt` and `vn`), the surface of
# scripts/raybench_sizes.py, and an XML scene around each. Then it times, ROUNDS times
# (default 3) alternately, the whole load of each scene, its mesh read and its BVH built:
#   mcrt     mcrt info SCENE.xml (its `loaded` line; the wall time of the process beside it)
#   mitsuba  mi.load_file(SCENE.xml) in llvm_ad_rgb, which also builds its Embree BVH
# and prints the best of each, their ratio, and mcrt's mesh and BVH bytes per triangle.
set -euo pipefail
out=${1:-load-bench}
n=${SIZE:-1000000}
rounds=${ROUNDS:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
mcrt="$root/target/release/mcrt"
mkdir -p "$out"
echo "# $(date -u +%FT%TZ) loadavg $(cut -d' ' -f1-3 /proc/loadavg) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
[ -f "$out/bumpy-$n-ply.xml" ] || python3 - "$out" "$n" "$root/scripts" <<'PY'
import sys, numpy as np
sys.path.insert(0, sys.argv[3])
from raybench_sizes import bumpy
out, n = sys.argv[1], int(sys.argv[2])
v, f = bumpy(n)
c = v - np.array([0, 1, 0], dtype="<f4")
nrm = (c / np.linalg.norm(c, axis=1, keepdims=True)).astype("<f4")
uv = np.stack([np.arctan2(c[:, 2], c[:, 0]) / (2 * np.pi) + 0.5, np.arccos(np.clip(c[:, 1] / np.linalg.norm(c, axis=1), -1, 1)) / np.pi], 1).astype("<f4")
with open(f"{out}/bumpy-{n}.ply", "wb") as fh:
    fh.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
              "property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n"
              f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n").encode())
    fh.write(np.concatenate([v, nrm, uv], 1).astype("<f4").tobytes())
    rec = np.zeros(len(f), dtype=[("n", "u1"), ("i", "<i4", 3)])
    rec["n"], rec["i"] = 3, f
    fh.write(rec.tobytes())
with open(f"{out}/bumpy-{n}.obj", "w") as fh:
    np.savetxt(fh, v, fmt="v %.6f %.6f %.6f")
    np.savetxt(fh, uv, fmt="vt %.6f %.6f")
    np.savetxt(fh, nrm, fmt="vn %.6f %.6f %.6f")
    g = f + 1
    np.savetxt(fh, np.repeat(g, 3, axis=1), fmt="f %d/%d/%d %d/%d/%d %d/%d/%d")
for kind in ["ply", "obj"]:
    with open(f"{out}/bumpy-{n}-{kind}.xml", "w") as fh:
        fh.write(f"""<scene version="3.0.0">
    <sensor type="perspective"><transform name="to_world"><lookat origin="0, 1.6, 4.2" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="64"/></film></sensor>
    <shape type="{kind}"><string name="filename" value="bumpy-{n}.{kind}"/></shape>
</scene>
""")
print(f"wrote {out}/bumpy-{n}.ply and .obj: {len(v)} vertices, {len(f)} triangles", file=sys.stderr)
PY
for kind in ply obj; do
  xml="$out/bumpy-$n-$kind.xml"
  best_m=1e9 best_b=1e9 wall_m=1e9 info=
  for _ in $(seq "$rounds"); do
    s=$(date +%s.%N); info=$("$mcrt" info "$xml"); e=$(date +%s.%N)
    m=$(echo "$info" | sed -n 's/^loaded *\([0-9.]*\) s.*/\1/p')
    best_m=$(python3 -c "print(min($best_m, $m))"); wall_m=$(python3 -c "print(min($wall_m, $e - $s))")
    b=$(python3 -c "
import time, mitsuba as mi
mi.set_variant('llvm_ad_rgb')
t = time.perf_counter(); mi.load_file('$xml'); print(time.perf_counter() - t)")
    best_b=$(python3 -c "print(min($best_b, $b))")
  done
  mesh=$(echo "$info" | sed -n 's/^meshes .* \([0-9.]* [kMG]*B\)$/\1/p')
  bvh=$(echo "$info" | sed -n 's/^bvh .* depth [0-9]*, \([0-9.]* [kMG]*B\) .*/\1/p')
  python3 -c "print('%s %d triangles: load + BVH, mcrt %.3f s (process %.3f s), mitsuba %.3f s, ratio %.2f; mcrt mesh %s, BVH %s' % ('$kind', $n, $best_m, $wall_m, $best_b, $best_m / $best_b, '$mesh', '$bvh'))"
done
