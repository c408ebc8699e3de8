#!/usr/bin/env bash
# Checks recordings with the official Rerun CLI of the SDK's version (issue 4):
#   1. a virtual environment with `pip install rerun-sdk==0.36.3` (reused when already there);
#   2. `rerun rrd verify` (footers checked) on every committed sample of recordings/;
#   3. `rerun rrd verify` on freshly written files: `caging export-samples` into a scratch folder,
#      GA and exact plans with --save, a plan with no cage, and a plan under RERUN=off;
#   4. a negative control: a truncated recording must be rejected (the check is not blind).
#
# Usage: tests/verify_recordings.sh            (from anywhere; needs python3 and cargo)
# Env:   RERUN_VENV   venv folder (default: target/rerun-venv-0.36.3 in the workspace)
#        CAGING       the caging binary (default: built with `cargo build -p caging-app`)
set -euo pipefail

RERUN_VERSION=0.36.3
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${RERUN_VENV:-$ROOT/target/rerun-venv-$RERUN_VERSION}"
SCRATCH="$(mktemp -d "${TMPDIR:-/tmp}/caging-verify.XXXXXX")"
trap 'rm -rf "$SCRATCH"' EXIT

# Keep Rerun's usage analytics off without touching the user's configuration.
export XDG_CONFIG_HOME="$SCRATCH/config"

if ! "$VENV/bin/rerun" --version 2>/dev/null | grep -q "rerun-cli $RERUN_VERSION "; then
    echo "== creating $VENV with rerun-sdk==$RERUN_VERSION"
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check "rerun-sdk==$RERUN_VERSION"
fi
RERUN="$VENV/bin/rerun"
"$RERUN" --version | grep -q "rerun-cli $RERUN_VERSION " || { echo "wrong rerun version: $("$RERUN" --version)"; exit 1; }
"$RERUN" analytics disable >/dev/null 2>&1 || true

if [[ -z "${CAGING:-}" ]]; then
    (cd "$ROOT" && cargo build --quiet -p caging-app --bin caging)
    CAGING="$ROOT/target/debug/caging"
fi

verify() {
    echo "== rerun rrd verify $*"
    "$RERUN" rrd verify --check-footers true "$@"
}

shopt -s nullglob
samples=("$ROOT"/recordings/*.rrd)
if (( ${#samples[@]} == 0 )); then
    echo "no samples in recordings/ (run: caging export-samples)"; exit 1
fi
verify "${samples[@]}"

fresh="$SCRATCH/fresh"
mkdir -p "$fresh"
(cd "$ROOT" && "$CAGING" export-samples --out "$fresh/samples" >/dev/null)
"$CAGING" plan polygon --solver ga --seed 1 --save "$fresh/polygon_ga.rrd" >/dev/null
"$CAGING" plan "$ROOT/assets/shapes/mug.json" --solver exact --save "$fresh/mug_exact.rrd" >/dev/null
"$CAGING" plan rectangle --finger-radius 0.004 --save "$fresh/rectangle_r.rrd" >/dev/null
code=0; "$CAGING" plan rectangle --max-fingers 3 --save "$fresh/no_cage.rrd" >/dev/null || code=$?
[[ $code == 3 ]] || { echo "expected exit 3 (no cage), got $code"; exit 1; }
RERUN=off "$CAGING" plan cylinder --save "$fresh/rerun_off.rrd" >/dev/null
if ls -A "$fresh" "$fresh/samples" | grep -q '\.tmp$'; then
    echo "temporary files left behind in $fresh"; exit 1
fi
verify "$fresh"/samples/*.rrd "$fresh"/*.rrd

# Negative control: the verifier must reject a recording cut short.
size=$(stat -c %s "$fresh/polygon_ga.rrd")
head -c $((size / 2)) "$fresh/polygon_ga.rrd" > "$SCRATCH/truncated.rrd"
if "$RERUN" rrd verify "$SCRATCH/truncated.rrd" >/dev/null 2>&1; then
    echo "rerun rrd verify accepted a truncated recording: the check is blind"; exit 1
fi
echo "== all recordings verified with rerun-cli $RERUN_VERSION (a truncated one was rejected)"
