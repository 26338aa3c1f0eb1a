#!/usr/bin/env bash
#SBATCH --job-name=armature-sweep
# One task of a sweep array (submit.sh): its shard from SLURM_ARRAY_TASK_ID / _COUNT.
#   sbatch --array=1-N sweep-task.sbatch ARMATURE CONFIG DIR
set -euo pipefail
exec "$1" sweep "$2" --shard auto --threads "${SLURM_CPUS_PER_TASK:-0}" -o "$3"
