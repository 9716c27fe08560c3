#!/usr/bin/env bash
# Side-by-side speed of mcrt, Mitsuba 3 and Embree on this machine, in one run.
#
#   scripts/bench_vs_references.sh SHARED_DIR VENV_PYTHON EMBREE_BENCH RAYBENCH_DATA
#
# SHARED_DIR     the folder with mitsuba/render.py and raybench/ (the benchmark inputs)
# VENV_PYTHON    a Python with mitsuba==3.9.1 and numpy (llvm_ad_rgb also needs libllvm19)
# EMBREE_BENCH   the compiled raybench/embree_bench.c (see raybench/README.md)
# RAYBENCH_DATA  the output folder of raybench/gen.py
# Set-up steps are in docs/benchmarks.md. Prints one line per measurement.
set -euo pipefail
shared=$1 py=$2 embree=$3 data=$4
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
mcrt="$root/target/release/mcrt"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "# $(date -u +%FT%TZ) loadavg $(cut -d' ' -f1-3 /proc/loadavg)"
echo "## Cornell box, 256x256, 256 spp, 2 threads"
for r in 1 2 3; do (cd "$tmp" && "$mcrt" render cornell --spp 256 --threads 2 -o c.pfm); done
"$py" "$shared/mitsuba/render.py" cornell --variant scalar_rgb --spp 64 | grep Msamples
"$py" "$shared/mitsuba/render.py" cornell --variant llvm_ad_rgb --spp 256 --repeat 2 | grep Msamples
echo "## sphere-1m, incoherent rays, closest hit"
for t in 1 2; do
  "$embree" "$data/sphere-1m.mesh" "$data/sphere-1m.incoherent.rays" --threads "$t" --reps 5 | grep -E '"what":"(build|closest)"' | sed -E 's/,"all_s".*//; s/^/embree threads='"$t"' /'
  "$mcrt" raybench "$data/sphere-1m.mesh" "$data/sphere-1m.incoherent.rays" --threads "$t" --reps 5 --build-reps 5 | sed 's/^/mcrt   /'
done
