#!/usr/bin/env bash
# Renders every picture of docs/tutorial.md into docs/img/tutorial/.
#   scripts/tutorial_pictures.sh                # builds mcrt (cargo build --release) and uses it
#   scripts/tutorial_pictures.sh PATH/TO/mcrt   # uses that binary
# THREADS=1 scripts/tutorial_pictures.sh renders on one thread; the pictures are the same for
# any thread count. Each picture is made by the command the tutorial shows, with -o NAME.png.
# Two things differ from the commands as printed there:
# - veach-mis is rendered with --size 256x171 instead of its 384x256 film (same camera: its
#   field of view is on the smaller axis), to keep the pictures small;
# - when pngquant is installed (Debian: apt-get install pngquant), every PNG is reduced to 256
#   colours without dithering, which keeps a noisy 256x256 picture under about 80 kB.
# The reference of step 5 (about 2 minutes on one core) goes to a temporary folder, removed at the end.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ $# -gt 1 ]]; then echo "usage: $0 [PATH/TO/mcrt]" >&2; exit 2; fi
if [[ $# -eq 1 ]]; then
    m=$1
else
    cargo build --release --manifest-path "$root/Cargo.toml" -q
    m="${CARGO_TARGET_DIR:-$root/target}/release/mcrt"
fi
[[ -x $m ]] || { echo "error: $m is not an executable" >&2; exit 2; }
threads=${THREADS:-0}
out="$root/docs/img/tutorial"
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Veach's scene at 256x171
veach=(veach-mis --size 256x171)

# shrink NAME: reduce docs/img/tutorial/NAME.png to 256 colours if pngquant is there
shrink() {
    if command -v pngquant >/dev/null; then
        pngquant --force --nofs --speed 1 --strip 256 --output "$out/$1.png" "$out/$1.png"
    fi
    echo "$1.png: $(wc -c <"$out/$1.png") bytes"
}

# pic NAME SCENE [mcrt render options]: docs/img/tutorial/NAME.png
pic() {
    name=$1 scene=$2
    shift 2
    "$m" render "$scene" --threads "$threads" -q -o "$out/$name.png" "$@"
    shrink "$name"
}

# 2. irradiance at the first hit, 16 spp
for s in uniform cosine light; do
    pic irradiance-$s cornell -i irradiance:strategy=$s --spp 16 --seed 1 --exposure -2
done

# 3. the area light by light sampling, 1, 9 and 36 spp
for n in 1 9 36; do
    pic area-$n cornell -i direct:strategy=light --spp $n --seed 1
done
for n in 9 36; do
    pic area-$n-stratified cornell -i direct:strategy=light --spp $n --seed 1 --sampler stratified
done

# 4. direct light on Veach's scene, 32 spp
pic veach-light "${veach[@]}" -i direct:strategy=light --spp 32 --seed 1
pic veach-bsdf "${veach[@]}" -i direct:strategy=bsdf --spp 32 --seed 1
pic veach-balance "${veach[@]}" -i direct:strategy=mis,heuristic=balance --spp 32 --seed 1
pic veach-power "${veach[@]}" -i direct:strategy=mis,heuristic=power --spp 32 --seed 1
# the MIS share image of the balance heuristic: --aov mis writes NAME.mis.png beside NAME.png
"$m" render "${veach[@]}" --threads "$threads" -q -i direct:strategy=mis,heuristic=balance --spp 32 --seed 1 --aov mis -o "$work/share.png"
mv "$work/share.mis.png" "$out/veach-share.png"
shrink veach-share

# 5. distribution ray tracing against the converged path-traced reference
pic reference cornell -i path:max_depth=-1 --spp 1024 --seed 100 -o "$work/ref.exr"
pic distribution-b4-d3 cornell -i distribution:branching=4,max_depth=3 --spp 4 --seed 1
pic distribution-b4-d5 cornell -i distribution:branching=4,max_depth=5 --spp 4 --seed 1

# 6. path tracing, 16 spp, and the error map of implicit lighting
for l in nee mis; do
    pic path-$l cornell -i path:lighting=$l,max_depth=-1 --spp 16 --seed 1
done
pic path-implicit cornell -i path:lighting=implicit,max_depth=-1 --spp 16 --seed 1 -o "$work/implicit.exr"
"$m" compare "$work/implicit.exr" "$work/ref.exr" --diff-abs "$out/path-implicit-error.png" >/dev/null
shrink path-implicit-error
