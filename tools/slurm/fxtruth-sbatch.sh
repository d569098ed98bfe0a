#!/bin/bash
# A sweep as a Slurm job array: N tasks each run `fxtruth sweep SPEC --shard I/N` on one shared
# store, then one job that depends on the whole array (afterok) assembles the tables from the
# store, computing nothing. Writes both sbatch scripts under OUT/slurm/ and submits them.
#
#   tools/slurm/fxtruth-sbatch.sh [--no-submit] SPEC N STORE OUT [-- SWEEP_ARGS...]
#
# STORE and OUT must be on a filesystem every node sees (NFS, Lustre, ...). Each shard writes its
# own tables, log and images to OUT/shards/I; the assembled tables go to OUT. SWEEP_ARGS go to
# every `fxtruth sweep` (e.g. --no-images, --filter, --resolution W H).
# Environment: FXTRUTH: the binary (default: fxtruth on PATH); FXTRUTH_SHARD_CPUS: cpus per
# task (default 1; Embree and the metrics use what the task is given); sbatch's own SBATCH_*
# variables (SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT, ...) apply to both jobs.
# Prints "array job ID" and "assemble job ID" (with --no-submit: the two sbatch commands).
set -euo pipefail

submit=1
if [ "${1:-}" = --no-submit ]; then submit=0; shift; fi
if [ $# -lt 4 ]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
spec=$1 count=$2 store=$3 out=$4
shift 4
if [ "${1:-}" = -- ]; then shift; fi
case $count in '' | *[!0-9]*) echo "fxtruth-sbatch: N '$count' is not a whole number" >&2; exit 2 ;; esac
if [ "$count" -lt 1 ]; then echo "fxtruth-sbatch: N must be at least 1" >&2; exit 2; fi
[ -f "$spec" ] || { echo "fxtruth-sbatch: $spec: no such spec file" >&2; exit 2; }

fxtruth=${FXTRUTH:-$(command -v fxtruth || true)}
[ -n "$fxtruth" ] && [ -x "$fxtruth" ] || { echo "fxtruth-sbatch: no fxtruth binary (set FXTRUTH=/path/to/fxtruth)" >&2; exit 2; }
cpus=${FXTRUTH_SHARD_CPUS:-1}

# Absolute paths: the jobs run on other nodes, maybe from another folder.
spec=$(realpath "$spec") fxtruth=$(realpath "$fxtruth")
store=$(realpath -m "$store") out=$(realpath -m "$out")
mkdir -p "$out/slurm" "$out/shards" "$store"

quoted=""
for arg in "$@"; do quoted+=" $(printf '%q' "$arg")"; done

cat >"$out/slurm/shards.sbatch" <<SCRIPT
#!/bin/bash
#SBATCH --job-name=fxtruth-shards
#SBATCH --array=0-$((count - 1))
#SBATCH --cpus-per-task=$cpus
#SBATCH --output=$out/slurm/shard-%a.log
set -euo pipefail
exec $(printf '%q' "$fxtruth") sweep $(printf '%q' "$spec") --shard "\$SLURM_ARRAY_TASK_ID/$count" \\
  --cache $(printf '%q' "$store") -o $(printf '%q' "$out")/shards/"\$SLURM_ARRAY_TASK_ID"$quoted
SCRIPT

cat >"$out/slurm/assemble.sbatch" <<SCRIPT
#!/bin/bash
#SBATCH --job-name=fxtruth-assemble
#SBATCH --cpus-per-task=1
#SBATCH --output=$out/slurm/assemble.log
set -euo pipefail
exec $(printf '%q' "$fxtruth") sweep $(printf '%q' "$spec") --assemble --cache $(printf '%q' "$store") \\
  -o $(printf '%q' "$out")$quoted
SCRIPT

if [ $submit = 0 ]; then
  echo "array=\$(sbatch --parsable $out/slurm/shards.sbatch)"
  echo "sbatch --dependency=afterok:\$array $out/slurm/assemble.sbatch"
  exit 0
fi
array=$(sbatch --parsable "$out/slurm/shards.sbatch")
array=${array%%;*}  # "ID;cluster" on multi-cluster setups
assemble=$(sbatch --parsable --dependency="afterok:$array" "$out/slurm/assemble.sbatch")
echo "array job $array"
echo "assemble job ${assemble%%;*}"
