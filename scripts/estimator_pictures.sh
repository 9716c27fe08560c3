#!/usr/bin/env bash
# Renders the pictures of docs/estimators.md (Cornell box, equal samples per pixel).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cargo build --release --manifest-path "$root/Cargo.toml" -q
m="$root/target/release/mcrt"
out="$root/docs/img"
mkdir -p "$out"
r() { name=$1; shift; "$m" render cornell --seed 1 -q -o "$out/$name.png" "$@"; }
r irradiance-uniform --spp 16 -i irradiance:strategy=uniform --exposure -2
r irradiance-cosine --spp 16 -i irradiance:strategy=cosine --exposure -2
r irradiance-light --spp 16 -i irradiance:strategy=light --exposure -2
r direct-uniform --spp 16 -i direct:strategy=uniform
r direct-bsdf --spp 16 -i direct:strategy=bsdf
r direct-light --spp 16 -i direct:strategy=light
r direct-mis --spp 16 -i direct:strategy=mis,heuristic=balance
r direct-mis-one --spp 16 -i direct:strategy=mis,mis=one
r distribution-b4-d3 --spp 4 -i distribution:branching=4,max_depth=3
r path-implicit --spp 16 -i path:lighting=implicit,rr=reflectance
r path-nee --spp 16 -i path:lighting=nee
r path-mis --spp 16 -i path:lighting=mis
r path-rr-weight --spp 16 -i path:rr=weight,rr_depth=1
r area-light-1spp --spp 1 --sampler stratified -i direct:strategy=light
r area-light-9spp --spp 9 --sampler stratified -i direct:strategy=light
r area-light-36spp --spp 36 --sampler stratified -i direct:strategy=light
