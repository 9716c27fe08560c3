#!/usr/bin/env bash
# mcrt's BVH beside Embree on the shared ray-benchmark inputs, in one run on one machine.
#
#   scripts/raybench_vs_embree.sh EMBREE_BENCH DATA [ROUNDS]
#
# EMBREE_BENCH  the compiled raybench/embree_bench.c, DATA the output folder of raybench/gen.py
# (set-up in docs/benchmarks.md). For each mesh (MESHES, default "sphere-1m soup-1m"), ray set
# (RAYSETS, default "primary incoherent"), query (closest, occluded) and thread count (1, 2),
# it runs Embree and mcrt alternately ROUNDS times (default 3, 5 repetitions each of the trace and,
# after a first build, of the build) and keeps each one's best
# repetition, so that a slow moment of a shared machine hurts neither side. It prints one
# line per case: both throughputs in Mrays/s, their ratio, both build times and their ratio,
# and what mcrt's traversal visits per ray.
set -euo pipefail
embree=$1 data=$2 rounds=${3:-3}
meshes=${MESHES:-sphere-1m soup-1m}
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
mcrt="$root/target/release/mcrt"
echo "# $(date -u +%FT%TZ) loadavg $(cut -d' ' -f1-3 /proc/loadavg) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
printf '%-10s %-10s %-8s %2s %9s %9s %6s %9s %9s %6s %s\n' mesh rays query th embree mcrt ratio e_build m_build ratio "mcrt per ray"
for m in $meshes; do
  for r in ${RAYSETS:-primary incoherent}; do
    for q in closest occluded; do
      for t in 1 2; do
        flag=()
        [ "$q" = occluded ] && flag=(--occlusion)
        eb=0 et=1e9 mb=0 mt=1e9 visits=
        for _ in $(seq "$rounds"); do
          # embree_bench prints a line per query kind; keep the best repetition
          read -r e_rays e_build < <("$embree" "$data/$m.mesh" "$data/$m.$r.rays" --threads "$t" --reps 5 |
            python3 -c '
import json, sys
rows = [json.loads(l) for l in sys.stdin if l.startswith("{")]
q = [x for x in rows if x.get("what") == sys.argv[1]][0]
b = [x for x in rows if x.get("what") == "build"][0]
print(max(q.get("mrays_max", q["mrays_median"]), 0), b["min_ms"])' "$q")
          read -r m_rays m_build v < <("$mcrt" raybench "$data/$m.mesh" "$data/$m.$r.rays" --threads "$t" --reps 5 --build-reps 5 "${flag[@]}" |
            python3 -c '
import json, sys
d = json.loads(sys.stdin.read())
print(d["rays"] / min(d["all_seconds"]) / 1e6, d["build_ms"],
      "nodes %.2f leaves %.2f packets %.2f" % (d["nodes_per_ray"], d["leaves_per_ray"], d["packets_per_ray"]))')
          eb=$(python3 -c "print(max($eb, $e_rays))"); et=$(python3 -c "print(min($et, $e_build))")
          mb=$(python3 -c "print(max($mb, $m_rays))"); mt=$(python3 -c "print(min($mt, $m_build))")
          visits=$v
        done
        python3 -c "print('%-10s %-10s %-8s %2d %9.3f %9.3f %6.2f %9.0f %9.0f %6.2f %s' % ('$m', '$r', '$q', $t, $eb, $mb, $mb / $eb, $et, $mt, $mt / $et, '$visits'))"
      done
    done
  done
done
