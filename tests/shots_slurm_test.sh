#!/usr/bin/env bash
# A shot list as a Slurm job array, the way docs/batch.md submits it, on a private
# single-node Slurm that this script starts and stops (munged, slurmctld and slurmd on
# their own socket, ports and state folder, as root): the array's two tasks must write
# exactly the images of one unsharded run, byte for byte. Skips (exit 77) without
# Debian's slurm-wlm and munge, or where the daemons cannot be started (not root, or no
# node comes up).
#   tests/shots_slurm_test.sh TERRAMARCH_BINARY SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
skip() {
  echo "SKIP: $*; the Slurm job array of docs/batch.md is not checked"
  exit 77
}
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (Debian: slurm-wlm, munge)"
done
[[ $(id -u) -eq 0 ]] || skip "a private Slurm needs root here (its daemons run as SlurmUser=root)"
dir=$(mktemp -d)
cleanup() {
  local pids=()
  for daemon in slurmd slurmctld munged; do
    [[ -f $dir/$daemon.pid ]] && pids+=("$(cat "$dir/$daemon.pid")")
  done
  ((${#pids[@]})) && kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 50); do  # until they are gone, then by force
    kill -0 "${pids[@]}" 2>/dev/null || break
    sleep 0.1
  done
  ((${#pids[@]})) && kill -9 "${pids[@]}" 2>/dev/null || true
  rm -rf "$dir"
  return 0
}
trap cleanup EXIT
mkdir -p "$dir/state" "$dir/spool"
host=$(hostname -s)
# Ports away from Slurm's defaults (6817, 6818), so that a real cluster's are untouched.
port=$((20000 + RANDOM % 20000))
head -c 1024 /dev/urandom >"$dir/munge.key"
chmod 600 "$dir/munge.key"
munged --force -S "$dir/munge.sock" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munge.seed" || skip "munged would not start"
cat >"$dir/slurm.conf" <<CONF
ClusterName=terramarch-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF" -c || skip "slurmctld would not start ($(tail -1 "$dir/slurmctld.log" 2>/dev/null))"
slurmd -f "$SLURM_CONF" || skip "slurmd would not start ($(tail -1 "$dir/slurmd.log" 2>/dev/null))"
for _ in $(seq 50); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 0.2
done
sinfo -h -o %t 2>/dev/null | grep -q idle || skip "the Slurm node did not come up ($(tail -1 "$dir/slurmd.log"))"

source "$(dirname "$0")/shots_lib.sh"
write_shot_list "$dir/shots.json" "$src"
cd "$dir"
"$bin" render --shots shots.json -q
# docs/batch.md's array job, two tasks, each its shard; --wait returns when both end.
sbatch --array=0-1 --wait -o "$dir/task-%a.out" --chdir "$dir" \
  --wrap "\"$bin\" render --shots shots.json --shard \$SLURM_ARRAY_TASK_ID/2 -o 'slurm/{index:02d}_{shot}.png' -q" \
  >/dev/null || { echo "FAIL: the job array failed:"; cat "$dir"/task-*.out; exit 1; }
expect_same_images whole slurm "the job array"
echo "PASS: a 2-task Slurm job array equals the whole run byte for byte"
