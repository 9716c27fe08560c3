#!/usr/bin/env bash
# The figures of docs/cluster.md: wall time of one render locally (--threads 2) and as 4
# parts through a one-node Slurm cluster (2 CPUs, 1 a part), and the fixed cost of a part
# (start, scene load, BVH build, EXR write, its share of the merge) on cornell and on a
# 1M-triangle mesh. Needs root (it starts the cluster of scripts/slurm-cluster.sh).
#   scripts/slurm-bench.sh [SPP]     (default 512, at 256x256)
set -euo pipefail
cd "$(dirname "$0")/.."
SPP=${1:-512}
cargo build --release -q -p mcrt-cli
MCRT=$(pwd)/target/release/mcrt
WORK=$(mktemp -d /var/tmp/mcrt-slurm-bench.XXXXXX)
export MCRT_SLURM_ROOT=$WORK/cluster
trap 'scripts/slurm-cluster.sh stop >/dev/null 2>&1 || true; rm -rf "$WORK"' EXIT
ENV_LINE=$(scripts/slurm-cluster.sh start)
eval "$ENV_LINE"
export SLURM_CONF
now() { date +%s.%N; }

t0=$(now)
"$MCRT" render cornell --size 256x256 --spp "$SPP" --threads 2 -o "$WORK/local.exr" -q
t1=$(now)
"$MCRT" slurm submit cornell --size 256x256 --spp "$SPP" --parts 4 --dir "$WORK/job" -o "$WORK/merged.exr" >/dev/null
while [ ! -e "$WORK/job/merge.state" ]; do sleep 0.05; done
t2=$(now)
same="the same file"
cmp -s "$WORK/merged.exr" "$WORK/local.exr" || same="files that differ: $("$MCRT" compare "$WORK/merged.exr" "$WORK/local.exr" 2>&1 | tr '\n' ' ')"
cp "$WORK/merged.exr" "$WORK/local.exr" /var/tmp/ 2>/dev/null || true
echo "cornell 256x256 at $SPP spp: local --threads 2 $(echo "$t1 - $t0" | bc) s; 4 parts through Slurm, submit to merged $(echo "$t2 - $t1" | bc) s; $same"

# fixed cost of a part: the time of a part of 1 and of 2 spp, extrapolated to 0 spp
python3 - "$WORK/sphere.obj" <<'PY'
import math, sys
# a UV sphere of 2·n·(n−1) ≈ 1M triangles
n = 708
with open(sys.argv[1], "w") as f:
    for i in range(n + 1):
        th = math.pi * i / n
        for j in range(n):
            ph = 2 * math.pi * j / n
            f.write(f"v {math.sin(th)*math.cos(ph):.6f} {math.cos(th):.6f} {math.sin(th)*math.sin(ph):.6f}\n")
    for i in range(n):
        for j in range(n):
            a, b = i * n + j + 1, i * n + (j + 1) % n + 1
            c, d = a + n, b + n
            if i > 0:
                f.write(f"f {a} {b} {c}\n")
            if i < n - 1:
                f.write(f"f {b} {d} {c}\n")
PY
sed -e 's|^type = "stratified"|type = "independent"|' -e 's|meshes/icosahedron.obj|'"$WORK"'/sphere.obj|' scenes/mesh.toml >"$WORK/mesh1m.toml"
cost() {
    local scene=$1 spp=$2 s e
    s=$(now)
    "$MCRT" render "$scene" --size 256x256 --spp "$spp" --part 0/1 --threads 1 -o "$WORK/p.exr" -q
    e=$(now)
    echo "$e - $s" | bc
}
for scene in cornell "$WORK/mesh1m.toml"; do
    a=$(cost "$scene" 1); b=$(cost "$scene" 2)
    # merging 4 parts of this film, per part
    for k in 0 1 2 3; do "$MCRT" render "$scene" --size 256x256 --spp 4 --part $k/4 --threads 1 -o "$WORK/part$k.exr" -q; done
    s=$(now); "$MCRT" merge "$WORK"/part?.exr -o "$WORK/all.exr" -q; e=$(now)
    echo "$(basename "$scene") 256x256: a part of 1 spp $a s, of 2 spp $b s: fixed cost $(echo "2 * $a - $b" | bc) s; merge of 4 parts $(echo "$e - $s" | bc) s"
done
