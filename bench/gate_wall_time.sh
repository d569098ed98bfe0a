#!/usr/bin/env bash
# Wall time of `fxtruth gate` on the default gate spec (sweeps/gate.sweep.json): the cold
# baseline (ground truth computed), a gate on unchanged shaders (every row from the store) and a
# gate on a comment-only shader edit (every row shaded and judged again, ground truth from the
# cache: what a CI job on a shader change pays). Usage: bench/gate_wall_time.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
fxtruth="${1:-$root/build/release}/app/fxtruth"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
echo "cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores"
t() {
  local s=$EPOCHREALTIME
  "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
  awk -v a="$s" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'
}
echo "baseline create (cold): $(t "$fxtruth" -q baseline create "$root/sweeps/gate.sweep.json" -b base -o run --cache cache) s"
echo "gate, unchanged shaders (warm): $(t "$fxtruth" -q gate -b base -o g1 --cache cache) s"
cp -r "$root/shaders" edited
sed -i 's|^void main() {|// a comment\nvoid main() {|' edited/ao/ao_gather.comp edited/motionblur/reconstruct.comp
echo "gate, comment-only edit (warm truth, every row re-shaded): $(t "$fxtruth" -q --shaders edited gate -b base -o g2 --cache cache) s"
