#!/usr/bin/env bash
# Renders the pictures of docs/estimators.md (equal samples per pixel within each group).
#   scripts/estimator_pictures.sh          # all of them
#   scripts/estimator_pictures.sh cornell  # only the Cornell box by each estimator
#   scripts/estimator_pictures.sh where    # only "Which estimator where" (the built-in variants)
# The binary is taken from $CARGO_TARGET_DIR when it is set, as cargo builds it there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
which=${1:-all}
case $which in all | cornell | where) ;; *) echo "usage: $0 [all|cornell|where]" >&2; exit 2 ;; esac
cargo build --release --manifest-path "$root/Cargo.toml" -q
m="${CARGO_TARGET_DIR:-$root/target}/release/mcrt"
out="$root/docs/img"
mkdir -p "$out"
# rs SCENE PICTURE [mcrt render options]: one picture of a scene, seed 1
rs() { scene=$1; name=$2; shift 2; "$m" render "$scene" --seed 1 -q -o "$out/$name.png" "$@"; }
r() { rs cornell "$@"; }

if [[ $which == all || $which == cornell ]]; then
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
fi

if [[ $which == all || $which == where ]]; then
# Veach's scene: one light sample or one BSDF sample or one of each per pixel sample
rs veach-mis veach-light --spp 32 -i direct:strategy=light
rs veach-mis veach-bsdf --spp 32 -i direct:strategy=bsdf
rs veach-mis veach-mis --spp 32 -i direct:strategy=mis
for l in implicit nee mis; do
    rs cornell-spheres spheres-$l --spp 32 -i path:lighting=$l
    rs cornell-glossy glossy-$l --spp 32 -i path:lighting=$l
done
rs cornell-point point-nee --spp 32 -i path:lighting=nee
rs cornell-background background-implicit --spp 32 -i path:lighting=implicit
rs cornell-background background-nee --spp 32 -i path:lighting=nee
rs cornell-small-light small-light-implicit --spp 32 -i path:lighting=implicit
rs cornell-small-light small-light-nee --spp 32 -i path:lighting=nee
for l in implicit nee mis; do
    rs materials materials-$l --spp 32 -i path:lighting=$l
done
for l in implicit nee mis; do
    rs room room-$l --spp 16 -i path:lighting=$l
done
fi
