#!/usr/bin/env bash
# Runs a voxcap batch on a real, single-node Slurm started here from Debian's packages
# (slurm-wlm, munge; apt-get install slurm-wlm munge): munged, slurmctld and slurmd with a
# throw-away configuration, then scripts/slurm/submit.sh, then checks batch.csv. Needs root (the
# daemons) and is not part of CI: a CI machine may be unable to start them. Exit 77 when Slurm is
# not installed. Usage: scripts/slurm/local_cluster_test.sh [VOXCAP_BINARY]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
voxcap="$(realpath "${1:-$root/build/bin/voxcap}")"
for b in slurmctld slurmd sbatch munged; do
  command -v "$b" >/dev/null || { echo "SKIP: $b not found (apt-get install slurm-wlm munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: the Slurm daemons need root here"; exit 77; }
work="$(mktemp -d /tmp/voxcap-slurm.XXXXXX)"
host="$(hostname -s)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  [ -f "$work/munge/munged.pid" ] && kill "$(cat "$work/munge/munged.pid")" 2>/dev/null || true
  wait 2>/dev/null || true
  echo "[slurm] logs kept in $work"
}
trap cleanup EXIT
mkdir -p "$work/state" "$work/spool" "$work/munge"
cat >"$work/slurm.conf" <<CONF
ClusterName=voxcaptest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPort=6917
SlurmdPort=6918
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host CPUs=$(nproc) RealMemory=$(($(free -m | awk '/^Mem:/ {print $2}') - 1024)) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
echo "[slurm] munged, slurmctld, slurmd on $host ($work)"
munged --force --socket="$work/munge/munge.socket.2" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" &
sleep 1
# Slurm's munge plugin reads the socket from its AuthInfo option.
sed -i "s|^AuthType=auth/munge|AuthType=auth/munge\nAuthInfo=socket=$work/munge/munge.socket.2|" "$SLURM_CONF"
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
sleep 2
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
for i in $(seq 1 30); do
  sinfo -h -o %T 2>/dev/null | grep -qE "idle|mixed" && break
  sleep 1
done
sinfo || true
sinfo -h -o %T | grep -qE "idle|mixed" || { tail -20 "$work"/slurm*.log; echo "FAIL: the node never came up"; exit 1; }

# Three takes, one broken, as in tests/slurm_array_test.sh.
cd "$work"
"$voxcap" synth --motion builtin:walk --rig tri3 --frames 60 --quiet --out walk >/dev/null
"$voxcap" synth --motion builtin:jog --rig tri3 --frames 60 --quiet --out jog >/dev/null
mkdir broken && echo "cameras: [{{" >broken/rig.yaml
printf 'pipeline: %s/pipelines/track.yaml\ntakes: [walk, broken, jog]\n' "$root" >m.yaml
VOXCAP="$voxcap" VOXCAP_MAX_RUNNING=2 bash "$root/scripts/slurm/submit.sh" m.yaml out --mem=1G | tee submit.log
summary_job="$(sed -n 's/.*summary job \([0-9]*\).*/\1/p' submit.log)"
for i in $(seq 1 300); do
  squeue -h -j "$summary_job" 2>/dev/null | grep -q . || break
  sleep 1
done
squeue || true
sacct 2>/dev/null | head -20 || true
[ -f out/batch.csv ] || { cat out/slurm/*.log; echo "FAIL: no batch.csv"; exit 1; }
cat out/batch.csv
grep -q "^walk,ok," out/batch.csv && grep -q "^jog,ok," out/batch.csv &&
  grep -q "^broken,failed," out/batch.csv || { echo "FAIL: unexpected states"; exit 1; }
echo "PASS: Slurm ran the array (3 tasks) and the summary on $host"
