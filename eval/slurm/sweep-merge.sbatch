#!/usr/bin/env bash
#SBATCH --job-name=armature-merge
# The merge of a sweep array's shards into DIR/NAME.csv and its report (submit.sh).
#   sbatch --dependency=afterok:ARRAY sweep-merge.sbatch ARMATURE CONFIG DIR TASKS
set -euo pipefail
armature=$1 config=$2 dir=$3 tasks=$4
name=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$config")
shards=()
for k in $(seq 1 "$tasks"); do shards+=("$dir/$name.shard-$k-of-$tasks.csv"); done
exec "$armature" sweep "$config" --merge "${shards[@]}" -o "$dir"
