#!/bin/bash
# A small sweep through a real one-node Slurm: tools/slurm/fxtruth-sbatch.sh submits it as a
# 4-task job array and a dependent assemble job; the assembled tables must equal a local run's
# (compare_tables.py). Brings Slurm up and down itself (slurm_cluster.sh); a missing slurm-wlm
# or munge fails the test.   Usage: slurm_array_test.sh FXTRUTH_BINARY SOURCE_DIR
set -euo pipefail
fxtruth=$1 source=$2
here=$source/tests/scaleout
. "$here/slurm_cluster.sh"

work=$(mktemp -d /tmp/fxtruth-slurm-test.XXXXXX)
cleanup() {
  slurm_cluster_stop
  rm -rf "$work"
}
trap cleanup EXIT
export XDG_CACHE_HOME=$work/xdg-cache

cat >"$work/small.sweep.json" <<'SPEC'
{
  "name": "slurm-small",
  "scenes": ["cornell-box", "floor-wall"],
  "resolution": [32, 18],
  "truth": {"ao": {"max_samples": [64, 128], "target_stderr": 0.05, "heightfield": false},
            "motion_blur": {"max_samples": 64, "target_stderr": 0.05}},
  "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
  "motion_blur": [{"tier": ["current-gen", "dx11"]}]
}
SPEC

slurm_cluster_start "$work/slurm"
"$fxtruth" -q sweep "$work/small.sweep.json" --no-images -o "$work/local"

submitted=$(FXTRUTH=$fxtruth "$source/tools/slurm/fxtruth-sbatch.sh" "$work/small.sweep.json" 4 "$work/store" \
  "$work/out" -- --no-images)
echo "$submitted"
array=$(echo "$submitted" | sed -n 's/^array job //p')
assemble=$(echo "$submitted" | sed -n 's/^assemble job //p')
[ -n "$array" ] && [ -n "$assemble" ] || { echo "no job ids in: $submitted" >&2; exit 1; }

# No accounting here: the assemble job's state from scontrol, until it leaves the queue's states.
state=""
for _ in $(seq 1 240); do
  state=$(scontrol show job "$assemble" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
  case $state in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) break ;; esac
  sleep 0.5
done
for log in "$work/out/slurm/"*.log; do echo "== $log"; tail -5 "$log"; done
[ "$state" = COMPLETED ] || { echo "the assemble job ended $state" >&2; scontrol show job "$array" >&2 || true; exit 1; }
for i in 0 1 2 3; do
  grep -q "rows (" "$work/out/slurm/shard-$i.log" || grep -q "no rows" "$work/out/slurm/shard-$i.log" ||
    { echo "shard $i did not finish" >&2; exit 1; }
done
grep -q "(0 computed, " "$work/out/slurm/assemble.log" || { echo "the assemble job computed rows" >&2; exit 1; }
grep -q "ground truth 0 computed" "$work/out/slurm/assemble.log" || { echo "the assemble job computed truth" >&2; exit 1; }
python3 "$here/compare_tables.py" "$work/local" "$work/out"
