#!/usr/bin/env bash
# Equal-time error of mcrt's samplers against Mitsuba 3's, in one run on one machine.
#
#   scripts/equal_time_vs_mitsuba.sh [SECONDS] [OUT_DIR]
#
# Needs python3 with mitsuba==3.9.1 and numpy (llvm_ad_rgb needs libllvm19), see
# docs/benchmarks.md. For each scene it renders a converged reference with mcrt (pmj sampler,
# a seed no timed render uses; kept in OUT_DIR and reused), then SECONDS of rendering (default
# 10) on 2 threads with each of mcrt's progressive samplers (`mcrt render --time`) and with
# each of Mitsuba's samplers at its warm speed (scripts/mitsuba/equal_time.py), and prints one
# line per render: scene, renderer, sampler, spp, seconds, relMSE against the reference
# (mcrt's `sobol+adaptive` is the sobol sampler with `--adaptive`).
#   cornell    crates/mcrt/tests/data/mitsuba/cbox.xml (Mitsuba's cornell_box()) at 256x256,
#              rendered by both
#   veach-mis  mcrt's built-in against Mitsuba on scenes/veach-mis.xml
#   veach-xml  scenes/veach-mis.xml rendered by both (mcrt reads it through its XML front end:
#              power heuristic, spheres sampled by area)
# SCENES="cornell veach-mis veach-xml" (the default) picks the scenes to run.
set -euo pipefail
scenes=" ${SCENES:-cornell veach-mis veach-xml} "
want() { [[ $scenes == *" $1 "* ]]; }
secs=${1:-10}
out=${2:-equal-time}
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
mcrt="$root/target/release/mcrt"
mkdir -p "$out"
echo "# $(date -u +%FT%TZ) loadavg $(cut -d' ' -f1-3 /proc/loadavg) seconds $secs"
relmse() { "$mcrt" compare "$1" "$2" --json | python3 -c 'import json,sys; print("%.4e" % json.load(sys.stdin)["relmse"])'; }
ref() { # name, spp, scene, mcrt args...
  local name=$1 spp=$2; shift 2
  [ -f "$out/$name.ref.exr" ] || "$mcrt" render "$@" --spp "$spp" --sampler pmj --seed 987654 --threads 2 -q -o "$out/$name.ref.exr"
}
cbox="$root/crates/mcrt/tests/data/mitsuba/cbox.xml"
# REF_SPP (default 4096) sets the references' spp: their own error adds to every relMSE
# measured against them, which hides the lowest errors (on veach-mis a 4096-spp reference is
# off by a relMSE of 8e-6 from a 16384-spp one)
ref_spp=${REF_SPP:-4096}
# (named by their spp: OUT_DIR/cbox.4096.ref.exr, OUT_DIR/veach.4096.ref.exr)
cref=cbox.$ref_spp vref=veach.$ref_spp
if want cornell; then ref "$cref" "$ref_spp" "$cbox" -D res=256; fi
if want veach-mis || want veach-xml; then ref "$vref" "$ref_spp" veach-mis; fi
run_mcrt() { # name, scene, ref, mcrt args...
  local name=$1 scene=$2 r=$3; shift 3
  for s in independent sobol pmj sobol+adaptive; do
    # `S+adaptive`: sampler S with adaptive sampling (its default pilot)
    local flags=(--sampler "${s%+adaptive}")
    [[ $s == *+adaptive ]] && flags+=(--adaptive)
    line=$("$mcrt" render "$scene" "$@" --time "$secs" --threads 2 "${flags[@]}" --seed 1 -o "$out/$name.mcrt.$s.exr" 2>&1 | tail -1)
    spp=$(echo "$line" | grep -o '[0-9]* spp' | head -1 | cut -d' ' -f1)
    t=$(echo "$line" | grep -o '[0-9.]* s,' | head -1 | cut -d' ' -f1)
    echo "$name mcrt $s spp $spp seconds $t relmse $(relmse "$out/$name.mcrt.$s.exr" "$out/$r.ref.exr")"
  done
}
run_mitsuba() { # name, xml, ref, -D args...
  local name=$1 xml=$2 r=$3; shift 3
  for s in independent stratified multijitter ldsampler orthogonal; do
    j=$(python3 "$root/scripts/mitsuba/equal_time.py" "$xml" --seconds "$secs" --sampler "$s" --threads 2 --seed 1 "$@" -o "$out/$name.mitsuba.$s.exr" 2>/dev/null | tail -1)
    spp=$(echo "$j" | python3 -c 'import json,sys; print(json.load(sys.stdin)["spp"])')
    t=$(echo "$j" | python3 -c 'import json,sys; print("%.2f" % json.load(sys.stdin)["seconds"])')
    echo "$name mitsuba $s spp $spp seconds $t relmse $(relmse "$out/$name.mitsuba.$s.exr" "$out/$r.ref.exr")"
  done
}
if want cornell; then
  run_mcrt cornell "$cbox" "$cref" -D res=256
  run_mitsuba cornell "$cbox" "$cref" -D res=256
fi
if want veach-mis; then
  run_mcrt veach-mis veach-mis "$vref"
  run_mitsuba veach-mis "$root/scenes/veach-mis.xml" "$vref"
fi
if want veach-xml; then run_mcrt veach-xml "$root/scenes/veach-mis.xml" "$vref"; fi
