#!/usr/bin/env bash
# Brings up a single-node Slurm on this machine (Debian's slurm-wlm and munge, as root), runs
# CONFIG as an array of TASKS shards with a dependent merge (submit.sh), waits, and compares the
# merged sweep with the same sweep run here in one process: every metric must be identical.
#   eval/slurm/single_node.sh ARMATURE CONFIG WORK TASKS
# Exit 0: identical; 1: they differ or a job failed; 3: Slurm could not start here (the reason
# is printed), which .ci/run reports without failing.
set -uo pipefail
armature=$(realpath "$1"); config=$(realpath "$2"); work=$3; tasks=$4
here=$(cd "$(dirname "$0")" && pwd)
cannot() { echo "single-node Slurm: cannot start here: $*" >&2; exit 3; }

[[ $(id -u) -eq 0 ]] || cannot "needs root to run munged, slurmctld and slurmd"
for p in slurmctld slurmd sbatch squeue munged; do command -v "$p" >/dev/null || cannot "$p not installed (slurm-wlm, munge)"; done
rm -rf "$work" && mkdir -p "$work"/{spool,state,log,out} || cannot "cannot create $work"
work=$(realpath "$work")

# munge: a fresh key, its own socket.
mkdir -p /etc/munge /var/lib/munge /var/log/munge /run/munge
[[ -s /etc/munge/munge.key ]] || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge 2>/dev/null
chmod 400 /etc/munge/munge.key
pgrep -x munged >/dev/null || su -s /bin/sh munge -c "munged" || cannot "munged did not start"

host=$(hostname -s)
cpus=$(nproc)
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
conf="$work/slurm.conf"
cat >"$conf" <<CONF
ClusterName=armature
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
stop() {
  [[ -f $work/slurmd.pid ]] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null
  [[ -f $work/slurmctld.pid ]] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null
}
trap stop EXIT
slurmctld -c -f "$conf" || cannot "slurmctld did not start: $(tail -3 "$work/log/slurmctld.log" 2>/dev/null)"
slurmd -f "$conf" || cannot "slurmd did not start: $(tail -3 "$work/log/slurmd.log" 2>/dev/null)"
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
  sleep 1
done
sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' ||
  cannot "the node did not come up: $(sinfo -h 2>&1 | head -2); $(tail -3 "$work/log/slurmd.log" 2>/dev/null)"

merge=$("$here/submit.sh" "$armature" "$config" "$work/out" "$tasks") || { echo "submit failed" >&2; exit 1; }
for _ in $(seq 900); do
  squeue -h 2>/dev/null | grep -q . || break
  sleep 1
done
state=$(sacct -n -X -j "$merge" -o State 2>/dev/null | head -1 | tr -d ' ')
name=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["name"])' "$config")
[[ -f $work/out/$name.csv ]] || { echo "no merged $name.csv (merge job $merge: ${state:-unknown}); logs in $work/out" >&2; exit 1; }

# The same sweep in one process, then every metric compared (timings apart).
"$armature" sweep "$config" -o "$work/local" --no-report >/dev/null || exit 1
python3 - "$work/out/$name.csv" "$work/local/$name.csv" <<'PY' || exit 1
import csv, sys
def rows(path):
    with open(path) as f:
        r = list(csv.DictReader(f))
    return {(x["run"], x["method"]): {k: v for k, v in x.items() if not k.startswith("seconds.")} for x in r}
a, b = rows(sys.argv[1]), rows(sys.argv[2])
if a != b:
    print(f"the Slurm sweep and the local one differ: {len(a)} vs {len(b)} rows", file=sys.stderr)
    sys.exit(1)
print(f"single-node Slurm: {len(a)} rows from the array and its merge, identical to one process's")
PY
