#!/bin/bash
# Runs a gripper-eval study as a Slurm job array, one shard per array task, and merges
# the shards once every task has succeeded:
#
#   sbatch --array=0-7 scripts/slurm/study.sbatch STUDY.yaml OUT
#
# Task K of the array runs `gripper-eval study STUDY.yaml --shard K+1/N --out OUT/shard-K`
# on the CPUs Slurm gave it. Task 0 also submits the merge job, which waits for the whole
# array (afterok) and writes OUT/study.sqlite, OUT/report.json, OUT/metrics.csv and
# OUT/plots/; it is cancelled if any task fails. A requeued or resubmitted task resumes
# its shard where it stopped (Slurm's SIGTERM at a time limit stops it cleanly).
# gripper-eval is $GRIPPER_EVAL, else build/gripper-eval under the submit folder, else
# the one on PATH. Relative paths are taken from the submit folder.
#SBATCH --job-name=gripper-eval-study
#SBATCH --output=gripper-eval-study-%A_%a.log
#SBATCH --requeue
set -euo pipefail

if [[ $# -ne 2 || -z "${SLURM_ARRAY_TASK_ID:-}" ]]; then
  echo "usage: sbatch --array=0-(N-1) $0 STUDY.yaml OUT" >&2
  exit 2
fi
study=$1
out=$2
cd "${SLURM_SUBMIT_DIR:-.}"
tool=${GRIPPER_EVAL:-}
if [[ -z "$tool" ]]; then
  if [[ -x build/gripper-eval ]]; then tool=$PWD/build/gripper-eval; else tool=gripper-eval; fi
fi

task=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
shards=$SLURM_ARRAY_TASK_COUNT
mkdir -p "$out"
# mkdir is atomic: a requeued task 0 does not submit a second merge.
if [[ $task -eq 0 ]] && mkdir "$out/.merge-submitted" 2>/dev/null; then
  shard_dirs=()
  for ((k = 0; k < shards; k++)); do shard_dirs+=("$out/shard-$k"); done
  sbatch --parsable --job-name=gripper-eval-merge --dependency="afterok:$SLURM_ARRAY_JOB_ID" \
    --kill-on-invalid-dep=yes --output="gripper-eval-merge-%j.log" \
    --wrap="$(printf '%q ' "$tool" merge "${shard_dirs[@]}" --out "$out")" >"$out/merge.jobid"
fi
exec "$tool" study "$study" --shard "$((task + 1))/$shards" --out "$out/shard-$task" \
  --threads "${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-1}}" --quiet
