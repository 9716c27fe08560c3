#!/usr/bin/env bash
# Path tracing on big meshes, mcrt beside Mitsuba 3, in one run on one machine.
#
#   scripts/mesh_render_vs_mitsuba.sh [OUT_DIR]
#
# Needs python3 with numpy and mitsuba==3.9.1 (llvm_ad_rgb needs libllvm19), see
# docs/benchmarks.md. For each triangle count in SIZES (default "20000 2000000 8000000") it
# writes, once, OUT_DIR/bumpy-N.obj (a sphere with bumps on it, N triangles: the surface of
# scripts/raybench_sizes.py) and
# OUT_DIR/bumpy-N.xml (that OBJ above a floor under a constant sky: path tracer, max_depth 8,
# 256x256, 16 spp, independent sampler). Then it renders the XML ROUNDS times (default 2)
# with each renderer, alternately, on 2 threads:
#   mcrt     mcrt render bumpy-N.xml (its summary line gives samples per second of the render
#            itself, after loading and the BVH build)
#   mitsuba  scripts/mitsuba/equal_time.py --spp 16 (the warm render, after loading and the
#            JIT compilation)
# and prints, per size, the best samples per second of each, their ratio, and each one's
# peak resident memory (/usr/bin/time) and wall time of the whole run (load included).
set -euo pipefail
out=${1:-mesh-bench}
sizes=${SIZES:-20000 2000000 8000000}
rounds=${ROUNDS:-2}
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
mcrt="$root/target/release/mcrt"
mkdir -p "$out"
echo "# $(date -u +%FT%TZ) loadavg $(cut -d' ' -f1-3 /proc/loadavg) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
for n in $sizes; do
  [ -f "$out/bumpy-$n.xml" ] || python3 - "$out" "$n" "$root/scripts" <<'EOF'
import sys, numpy as np
sys.path.insert(0, sys.argv[3])
from raybench_sizes import bumpy
out, n = sys.argv[1], int(sys.argv[2])
v, f = bumpy(n)
f = f + 1
with open(f"{out}/bumpy-{n}.obj", "w") as fh:
    fh.write(f"# {len(f)} triangles\n")
    np.savetxt(fh, v, fmt="v %.6f %.6f %.6f")
    np.savetxt(fh, f, fmt="f %d %d %d")
with open(f"{out}/bumpy-{n}.xml", "w") as fh:
    fh.write(f"""<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 1.6, 4.2" target="0, 0.8, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
        <film type="hdrfilm"><integer name="width" value="256"/><integer name="height" value="256"/>
            <rfilter type="box"/></film>
    </sensor>
    <shape type="obj">
        <string name="filename" value="bumpy-{n}.obj"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.5, 0.3"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="10"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
""")
print(f"wrote {out}/bumpy-{n}.obj: {len(v)} vertices, {len(f)} triangles", file=sys.stderr)
EOF
  best_m=0 best_b=0 rss_m=0 rss_b=0 wall_m=0 wall_b=0
  for _ in $(seq "$rounds"); do
    line=$( { /usr/bin/time -f 'RSS %M WALL %e' "$mcrt" render "$out/bumpy-$n.xml" --threads 2 --seed 1 -o "$out/bumpy-$n.mcrt.exr"; } 2>&1 )
    m=$(echo "$line" | grep -o '[0-9.]* Msamples/s' | tail -1 | cut -d' ' -f1)
    best_m=$(python3 -c "print(max($best_m, $m * 1e6))")
    rss_m=$(echo "$line" | sed -n 's/.*RSS \([0-9]*\) WALL.*/\1/p'); wall_m=$(echo "$line" | sed -n 's/.*WALL \([0-9.]*\).*/\1/p')
    line=$( { /usr/bin/time -f 'RSS %M WALL %e' python3 "$root/scripts/mitsuba/equal_time.py" "$out/bumpy-$n.xml" --spp 16 --sampler independent --threads 2 --seed 1 -o "$out/bumpy-$n.mitsuba.exr"; } 2>&1 )
    b=$(echo "$line" | grep '^{' | python3 -c 'import json,sys; print(json.loads(sys.stdin.read())["samples_per_second"])')
    best_b=$(python3 -c "print(max($best_b, $b))")
    rss_b=$(echo "$line" | sed -n 's/.*RSS \([0-9]*\) WALL.*/\1/p'); wall_b=$(echo "$line" | sed -n 's/.*WALL \([0-9.]*\).*/\1/p')
  done
  python3 -c "print('%9d triangles: mcrt %.3f Msamples/s, mitsuba %.3f Msamples/s, ratio %.2f; peak RSS mcrt %.0f MB, mitsuba %.0f MB; whole run mcrt %.1f s, mitsuba %.1f s' % ($n, $best_m / 1e6, $best_b / 1e6, $best_m / $best_b, $rss_m / 1024, $rss_b / 1024, $wall_m, $wall_b))"
done
