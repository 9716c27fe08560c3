#!/usr/bin/env bash
# Samples per second of mcrt and Mitsuba 3 on the same Mitsuba XML scene, in one run.
#
#   scripts/xml_speed_vs_mitsuba.sh SCENE.xml [SPP] [ROUNDS]
#
# e.g. scripts/xml_speed_vs_mitsuba.sh scenes/materials.xml 256 3
#
# Needs python3 with numpy and mitsuba==3.9.1 (llvm_ad_rgb needs libllvm19), see
# docs/benchmarks.md. Renders the scene ROUNDS times (default 3) with each renderer,
# alternately, on 2 threads, at SPP samples per pixel (default 128) with the independent
# sampler:
#   mcrt     mcrt render SCENE --spp SPP (its summary line: samples per second of the render
#            itself, after loading and building)
#   mitsuba  scripts/mitsuba/equal_time.py --spp SPP (the warm render, after loading and the
#            JIT compilation)
# and prints the best samples per second of each and their ratio mcrt / Mitsuba.
set -euo pipefail
scene=$1 spp=${2:-128} rounds=${3:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
mcrt="$root/target/release/mcrt"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "# $(date -u +%FT%TZ) loadavg $(cut -d' ' -f1-3 /proc/loadavg) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
best_m=0 best_b=0
for r in $(seq "$rounds"); do
  m=$("$mcrt" render "$scene" --spp "$spp" --threads 2 --seed "$r" -o "$tmp/mcrt.exr" 2>&1 | grep -o '[0-9.]* Msamples/s' | tail -1 | cut -d' ' -f1)
  b=$(python3 "$root/scripts/mitsuba/equal_time.py" "$scene" --spp "$spp" --sampler independent --threads 2 --seed "$r" -o "$tmp/mitsuba.exr" | grep '^{' | python3 -c 'import json,sys; print(json.loads(sys.stdin.read())["samples_per_second"] / 1e6)')
  echo "round $r: mcrt $m Msamples/s, mitsuba $b Msamples/s"
  best_m=$(python3 -c "print(max($best_m, $m))") best_b=$(python3 -c "print(max($best_b, $b))")
done
python3 -c "print('%s, %s spp: best mcrt %.3f Msamples/s, mitsuba %.3f Msamples/s, ratio %.2f' % ('$scene', $spp, $best_m, $best_b, $best_m / $best_b))"
