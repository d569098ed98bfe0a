#!/usr/bin/env bash
# Wall time of one sweep run as 1, 2 and 4 shards at once on this machine, each on a fresh store,
# then --assemble (nothing computed), against the cost model's estimate from --dry-run. On a
# 2-core machine this shows the overhead of sharding (each shard loads its scenes, starts Vulkan,
# builds its BVHs) and oversubscription, not scaling: Embree and TBB already use both cores in
# one process. Usage: bench/shard_wall_time.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
fxtruth="${1:-$root/build/release}/app/fxtruth"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
export XDG_CACHE_HOME=$work/xdg-cache
echo "cpu: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
# 2 scenes x 2 AO budgets, and motion blur (cornell-box), x 2 tiers: 5 truth groups, 10 rows, at 160x90.
cat >bench.sweep.json <<'SPEC'
{
  "name": "shard-bench",
  "scenes": ["cornell-box", "floor-wall"],
  "resolution": [160, 90],
  "truth": {"ao": {"max_samples": [256, 512], "target_stderr": 0.01, "heightfield": false},
            "motion_blur": {"max_samples": 256, "target_stderr": 0.01}},
  "ao": [{"tier": ["current-gen", "dx11"], "radius": 0.5}],
  "motion_blur": [{"tier": ["current-gen", "dx11"]}]
}
SPEC
"$fxtruth" sweep bench.sweep.json --dry-run --shard 0/4 -o dry | sed -n '/^cost/,$p'

# Runs N shards of the spec at once on store-N; prints the wall seconds.
shards() {
  local n=$1 s=$EPOCHREALTIME pids=() i
  for ((i = 0; i < n; i++)); do
    "$fxtruth" -q sweep bench.sweep.json --no-images --shard "$i/$n" --cache "store-$n" -o "out-$n/$i" \
      >"log-$n-$i" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || { echo "a shard of $n failed" >&2; cat log-$n-* >&2; exit 1; }; done
  awk -v a="$s" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'
}
one=$(shards 1)
echo "1 shard:  $one s"
for n in 2 4; do
  w=$(shards "$n")
  awk -v n="$n" -v w="$w" -v one="$one" 'BEGIN { printf "%d shards: %s s (%.2f of 1 shard)\n", n, w, w / one }'
done
s=$EPOCHREALTIME
"$fxtruth" sweep bench.sweep.json --no-images --assemble --cache store-4 -o assembled | tail -2 | head -1
awk -v a="$s" -v b="$EPOCHREALTIME" 'BEGIN { printf "assemble: %.1f s\n", b - a }'
python3 "$root/tests/scaleout/compare_tables.py" out-1/0 assembled
