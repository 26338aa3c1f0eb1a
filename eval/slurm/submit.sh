#!/usr/bin/env bash
# Submits a sweep to Slurm: an array of TASKS jobs, each running its shard (--shard auto), and a
# merge that runs when every task has succeeded. Prints the merge job's id.
#   eval/slurm/submit.sh ARMATURE CONFIG DIR TASKS [sbatch options...]
# e.g. eval/slurm/submit.sh build/eval/armature results/sweep_robustness.json results 16 --partition=cpu
# Each task uses the cores Slurm gives it (--cpus-per-task, default 2 here); outputs are
# DIR/NAME.shard-K-of-TASKS.csv, then DIR/NAME.csv and its report; logs DIR/slurm-*.out.
set -euo pipefail
armature=$(realpath "$1"); config=$(realpath "$2"); dir=$(realpath -m "$3"); tasks=$4; shift 4
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir"
array=$(sbatch --parsable --array=1-"$tasks" --cpus-per-task="${CPUS:-2}" --output="$dir/slurm-%A_%a.out" "$@" \
        "$here/sweep-task.sbatch" "$armature" "$config" "$dir")
sbatch --parsable --dependency=afterok:"${array%%;*}" --output="$dir/slurm-merge-%j.out" "$@" \
       "$here/sweep-merge.sbatch" "$armature" "$config" "$dir" "$tasks"
