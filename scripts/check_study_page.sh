#!/usr/bin/env bash
# Opens a page written by `mcrt study` in headless Chromium and checks that every image on it
# loads.
#
#   scripts/check_study_page.sh DIR/index.html
#
# The page itself has no script. A copy of it, made beside it so that its relative links still
# resolve, gets one inline script that runs on the window's load event, after every image has
# loaded or failed. It counts the <img> elements whose naturalWidth is 0 (missing file, or not
# an image the browser can decode) and writes the result into the document. Chromium's
# --dump-dom prints the document after the page has loaded; --virtual-time-budget makes it
# wait for the load event. The result line is then read from the printed DOM:
#
#   IMAGE-CHECK loaded=11 broken=0
#   IMAGE-CHECK loaded=10 broken=1 estimator-1-abs.png
#
# The script prints that line and exits 0 if no image is broken, 1 if one is, 2 on bad usage,
# and 77 if no browser can be had (a skip, not a failure). Without a browser it installs
# Debian's `chromium` with apt-get when it runs as root (or with password-less sudo). It tries
# this at most once per marker file: $MCRT_BROWSER_INSTALL_MARKER, by default in $TMPDIR or
# /tmp. A failed install is then not retried on every test run.
set -uo pipefail

if [ $# -ne 1 ] || [ ! -f "$1" ]; then
    echo "usage: $0 PAGE.html (an existing file)" >&2
    exit 2
fi
page=$1
marker=${MCRT_BROWSER_INSTALL_MARKER:-${TMPDIR:-/tmp}/mcrt-chromium-install-tried}

find_browser() {
    local b
    for b in chromium chromium-browser google-chrome; do
        if command -v "$b" >/dev/null 2>&1; then
            command -v "$b"
            return 0
        fi
    done
    return 1
}

skip() {
    echo "SKIP: $*"
    exit 77
}

browser=$(find_browser)
if [ -z "$browser" ]; then
    if [ -e "$marker" ]; then
        skip "no chromium on this machine, and installing it was already tried once (remove $marker to try again)"
    fi
    if [ "$(id -u)" = 0 ]; then
        sudo=()
    elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
        sudo=(sudo -n)
    else
        skip "no chromium on this machine, and apt-get cannot be run (not root, no password-less sudo)"
    fi
    if ! command -v apt-get >/dev/null 2>&1; then
        skip "no chromium on this machine, and no apt-get to install it"
    fi
    : >"$marker" 2>/dev/null || true
    echo "installing Debian's chromium with apt-get (once; see $marker)" >&2
    log=$(mktemp)
    export DEBIAN_FRONTEND=noninteractive
    # the package lists may be missing or stale on a fresh machine: update, then try again
    if ! timeout 600 ${sudo[@]+"${sudo[@]}"} apt-get install -y -qq chromium >"$log" 2>&1; then
        timeout 300 ${sudo[@]+"${sudo[@]}"} apt-get update -qq >>"$log" 2>&1
        timeout 600 ${sudo[@]+"${sudo[@]}"} apt-get install -y -qq chromium >>"$log" 2>&1
    fi
    browser=$(find_browser)
    if [ -z "$browser" ]; then
        tail -n 3 "$log" >&2
        rm -f "$log"
        skip "chromium could not be installed with apt-get"
    fi
    rm -f "$log"
fi

dir=$(cd "$(dirname "$page")" && pwd)
probe="$dir/.image-check-$$.html"
trap 'rm -f "$probe"' EXIT
check='<script>
window.addEventListener("load", function () {
  var broken = [];
  for (var i = 0; i < document.images.length; i++) {
    var img = document.images[i];
    if (!img.complete || img.naturalWidth === 0) { broken.push(img.getAttribute("src")); }
  }
  var out = document.createElement("pre");
  out.id = "image-check";
  // the tag is split so that the text of this script, which --dump-dom prints too, never matches
  out.textContent = "IMAGE" + "-CHECK loaded=" + (document.images.length - broken.length) + " broken=" + broken.length +
    (broken.length ? " " + broken.join(" ") : "");
  document.body.appendChild(out);
});
</script>'
if ! grep -q '</body>' "$page"; then
    echo "IMAGE-CHECK error: $page has no </body>"
    exit 1
fi
# the check goes just before </body>; awk keeps every other byte of the page
awk -v check="$check" '{ i = index($0, "</body>"); if (i) { print substr($0, 1, i - 1) check substr($0, i) } else { print } }' "$page" >"$probe"

dom=$(timeout 90 "$browser" --headless --disable-gpu --no-sandbox --no-first-run --disable-extensions \
    --virtual-time-budget=10000 --dump-dom "file://$probe" 2>/dev/null)
line=$(printf '%s\n' "$dom" | grep -o 'IMAGE-CHECK loaded=[0-9][^<]*' | head -n 1)
if [ -z "$line" ]; then
    echo "IMAGE-CHECK error: the check did not run (browser: $browser); is the page valid HTML?"
    exit 1
fi
echo "$line"
case "$line" in
*" broken=0") exit 0 ;;
*) exit 1 ;;
esac
