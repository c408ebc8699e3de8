#!/usr/bin/env bash
# Renders every sample recording of recordings/ with Rerun's own viewer (rerun-sdk==0.36.3),
# offscreen, the way a user opens it, and fails on a failed or blank render (issue 13):
#   xvfb-run -a rerun FILE.rrd --window-size 1400x900 --screenshot-to OUT.png
# with WGPU_BACKEND=vulkan on Mesa's llvmpipe (Debian's mesa-vulkan-drivers; the viewer's GL path
# lacks a texture format it needs). A render passes when the screenshot exists and its scene view
# (15 % to 60 % of the window width, clear of a side panel, below the top bar) is not blank: at least 0.5 % of its pixels
# differ from its background colour and at least 0.2 % are saturated colour (fingers, C-space
# regions; Rerun's welcome, loading and error screens are grey). A negative control
# (an empty file, which opens to no scene) must fail the same check, so the check is not blind.
#
# Usage: tests/render_recordings.sh [--update]   --update also writes the downscaled screenshots
#                                                 shown by recordings/README.md
# Needs: xvfb-run, mesa-vulkan-drivers, python3 (installed by .ci/run).
set -euo pipefail

RERUN_VERSION=0.36.3
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${RERUN_VENV:-$ROOT/target/rerun-venv-$RERUN_VERSION}"
SCRATCH="$(mktemp -d "${TMPDIR:-/tmp}/caging-render.XXXXXX")"
trap 'rm -rf "$SCRATCH"' EXIT
export XDG_CONFIG_HOME="$SCRATCH/config"
UPDATE=0
[[ "${1:-}" == "--update" ]] && UPDATE=1

if ! "$VENV/bin/rerun" --version 2>/dev/null | grep -q "rerun-cli $RERUN_VERSION "; then
    echo "== creating $VENV with rerun-sdk==$RERUN_VERSION"
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check "rerun-sdk==$RERUN_VERSION"
fi
if ! "$VENV/bin/python" -c "import PIL" 2>/dev/null; then
    "$VENV/bin/pip" install --quiet --disable-pip-version-check pillow
fi
RERUN="$VENV/bin/rerun"
"$RERUN" analytics disable >/dev/null 2>&1 || true

# Renders $1 into $2; the viewer exits with a panic after saving the screenshot in 0.36.3, so
# its exit code is not the verdict: the picture is.
render() {
    rm -f "$2"
    WGPU_BACKEND=vulkan timeout 300 xvfb-run -a -s "-screen 0 1400x900x24" \
        "$RERUN" "$1" --window-size 1400x900 --screenshot-to "$2" >"$2.log" 2>&1 || true
}

# Prints "ok …" or "blank …"/"missing …" for screenshot $1.
judge() {
    "$VENV/bin/python" - "$1" <<'PY'
import sys
from collections import Counter
from PIL import Image
path = sys.argv[1]
try:
    im = Image.open(path).convert("RGB")
except Exception as e:
    print(f"missing: {e}"); sys.exit(0)
w, h = im.size
scene = im.crop((int(0.15 * w), int(0.06 * h), int(0.6 * w), int(0.7 * h))).reduce(2)
pixels = list(scene.get_flattened_data() if hasattr(scene, "get_flattened_data") else scene.getdata())
bg, _ = Counter(pixels).most_common(1)[0]
differ = sum(1 for p in pixels if sum(abs(a - b) for a, b in zip(p, bg)) > 48)
# Rerun's own screens (welcome, loading, errors) are grey; the plan draws in colour.
colour = sum(1 for p in pixels if max(p) - min(p) > 80)
share, coloured = differ / len(pixels), colour / len(pixels)
verdict = "ok" if share >= 0.005 and coloured >= 0.002 else "blank"
print(f"{verdict}: {100 * share:.2f} % of the scene drawn, {100 * coloured:.2f} % in colour")
PY
}

shopt -s nullglob
samples=("$ROOT"/recordings/*.rrd)
(( ${#samples[@]} > 0 )) || { echo "no samples in recordings/"; exit 1; }
failed=0
for f in "${samples[@]}"; do
    name="$(basename "$f" .rrd)"
    out="$SCRATCH/$name.png"
    render "$f" "$out"
    verdict="$(judge "$out")"
    echo "== $name: $verdict"
    if [[ "$verdict" != ok* ]]; then
        failed=1
        tail -5 "$out.log" || true
    elif (( UPDATE )); then
        mkdir -p "$ROOT/recordings/screenshots"
        "$VENV/bin/python" -c "
import sys; from PIL import Image
im = Image.open(sys.argv[1]).convert('RGB'); im.thumbnail((1400, 900)); im.save(sys.argv[2], optimize=True)
" "$out" "$ROOT/recordings/screenshots/$name.png"
    fi
done

: > "$SCRATCH/empty.rrd"
render "$SCRATCH/empty.rrd" "$SCRATCH/empty.png"
control="$(judge "$SCRATCH/empty.png")"
echo "== negative control (empty file): $control"
[[ "$control" != ok* ]] || { echo "an empty recording passed the render check: the check is blind"; exit 1; }
(( failed == 0 )) || { echo "some recordings did not render"; exit 1; }
echo "== all ${#samples[@]} sample recordings rendered by rerun $RERUN_VERSION"
