#!/usr/bin/env bash
# The small study (2 grippers x table x 2 seeds) run whole, and submitted with
# scripts/slurm/study.sbatch as a 2-task job array on a local one-node Slurm cluster:
# the merged metrics.csv must be the same.
#   tests/slurm/study_slurm_test.sh path/to/gripper-eval
set -euo pipefail
tool=$(realpath "$1")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cat >small.yaml <<YAML
name: small
grippers: [$root/data/grippers/a_standard.yaml, $root/data/grippers/c_flat.yaml]
tasks: [$root/data/tasks/table_cylinders.yaml]
seeds: 2
overrides: {samples: 60}
YAML
"$tool" study small.yaml --out whole --quiet >/dev/null

export GRIPPER_EVAL=$tool
"$root/tests/slurm/with_local_cluster.sh" bash -euo pipefail -c '
  sbatch --wait --array=0-1 "$0/scripts/slurm/study.sbatch" small.yaml out
  merge=$(cat out/merge.jobid)
  # The merge starts once the array is done; wait for it to leave the queue.
  for _ in $(seq 1 120); do
    [[ -z "$(squeue -h -j "$merge" 2>/dev/null)" ]] && break
    sleep 1
  done
  cat gripper-eval-merge-*.log
' "$root"

if ! cmp whole/metrics.csv out/metrics.csv; then
  diff whole/metrics.csv out/metrics.csv || true
  exit 1
fi
grep -q '"complete": true' out/report.json
echo "slurm study: merged metrics.csv equals the whole run's"
