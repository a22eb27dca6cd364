#!/usr/bin/env bash
# A real Slurm run of a coco_bench sweep on this machine: munged, slurmctld -D and slurmd -D
# with a one-node slurm.conf generated in a temporary folder (loopback only), the sweep
# submitted by bench/slurm/submit.sh as a 3-task array with the annotators' stand-in started
# by each task on ports of its own, the merge job after it (afterok), and the merged rows
# compared with a one-process run of the same sweep: identical except planning_s (wall time).
# Everything it started is stopped at the end; bounded in time.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
SRC="${COCO_SOURCE_DIR:-$ROOT}"
HK="$SRC/../shared/housekeep/housekeep_rankings.csv"
fail() { echo "FAIL: $*"; for f in "$T"/slurmctld.log "$T"/slurmd.log "$T"/sweep/logs/*.log; do [[ -f $f ]] && { echo "--- $f"; tail -15 "$f"; }; done; exit 1; }
for b in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
  command -v $b >/dev/null || { echo "FAIL: $b missing (scripts/setup.sh installs slurm-wlm and munge)"; exit 1; }
done
[[ "$(id -u)" == 0 ]] || { echo "FAIL: needs root to run slurmd here (CI and the dev VMs run as root)"; exit 1; }
T="$(mktemp -d /tmp/coco_slurm.XXXXXX)"
chmod 755 "$T"
pids=()
cleanup() {
  [[ -n "${SLURM_CONF:-}" ]] && scancel --quiet --user=root 2>/dev/null || true
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pkill -f "standin_server.py --host 127.0.0.1 --port 2[0-9][0-9][0-9]2" 2>/dev/null || true
  rm -rf "$T"
}
trap cleanup EXIT
H="$(hostname -s)"
mkdir -p "$T/state" "$T/spool"
mungekey -c -k "$T/munge.key" -b 1024 && chmod 400 "$T/munge.key"
munged -f -F -S "$T/munge.socket" --key-file="$T/munge.key" --log-file="$T/munged.log" \
  --pid-file="$T/munged.pid" --seed-file="$T/munged.seed" >"$T/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 50); do [[ -S "$T/munge.socket" ]] && break; sleep 0.1; done
cat >"$T/slurm.conf" <<CONF
ClusterName=coco_test
SlurmctldHost=$H(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$T/munge.socket
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
NodeName=$H NodeAddr=127.0.0.1 CPUs=2 RealMemory=4000 State=UNKNOWN
PartitionName=test Nodes=$H Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -c >"$T/slurmctld.out" 2>&1 &
pids+=($!)
sleep 1
slurmd -D -N "$H" >"$T/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T | grep -q idle || fail "the node did not come up"
echo "== slurm up: $(sinfo -h -o '%P %D %T')"

ARGS=(--housekeep "$HK" --layouts 4r8s --problems 4 --methods baseline,mcqa,oracle --jobs 1 --variant standin_q1)
cd "$ROOT"
t0=$(date +%s)
ids="$(bench/slurm/submit.sh --shards 3 --out "$T/sweep" --servers standin --config config/standin.yaml -- "${ARGS[@]}")"
echo "== submitted: $ids"
array="${ids#array=}"; array="${array%% *}"; merge="${ids##*merge=}"
state() { scontrol show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' '; }
for _ in $(seq 1 240); do
  s="$(state "$merge")"
  [[ "$s" == *COMPLETED* || "$s" == *FAILED* || "$s" == *CANCELLED* || -z "$s" ]] && break
  sleep 1
done
echo "== array: $(state "$array")merge: $(state "$merge")($(( $(date +%s) - t0 )) s)"
[[ "$(state "$merge")" == "JobState=COMPLETED " ]] || { scontrol show job "$array" | grep -E "JobState|Reason" | head -4; fail "the merge job did not complete"; }
for i in 0 1 2; do [[ -s "$T/sweep/shard_$i/episodes.csv" ]] || fail "shard $i wrote no episodes"; done
[[ -s "$T/sweep/merged/summary.md" ]] || fail "no merged summary"
[[ -s "$T/sweep/cache/merged.sqlite" ]] || fail "no merged cache"

echo "== one process, the same sweep"
"$BUILD/bin/coco_annotations" --housekeep "$HK" --out "$T/annotations.json" 2>/dev/null
/usr/bin/python3 modules/llm/model_servers/standin_server.py --host 127.0.0.1 --port 28292 \
  --table "$T/annotations.json" >"$T/standin.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do curl -sf http://127.0.0.1:28292/health >/dev/null && break; sleep 0.1; done
printf 'llm:\n  completions_base_url: "http://127.0.0.1:28292/v1"\n  cache_path: "%s"\n' "$T/one.sqlite" >"$T/one.yaml"
"$BUILD/bin/coco_bench" "${ARGS[@]}" --config config/coco.yaml --config config/standin.yaml --config "$T/one.yaml" --max-fallbacks 0 --out "$T/one" 2>"$T/one.log" \
  || { tail "$T/one.log"; fail "the one-process run failed"; }
a="$(tail -n +2 "$T/sweep/merged/episodes.csv" | cut -d, -f1-5,7-10,12- | sort)"
b="$(tail -n +2 "$T/one/episodes.csv" | cut -d, -f1-5,7-10,12- | sort)"
n=$(wc -l <<<"$b")
(( n == 12 )) || fail "the one-process run has $n rows, expected 12"
[[ "$a" == "$b" ]] || { diff <(echo "$a") <(echo "$b"); fail "the Slurm rows differ from the one-process run"; }
echo "PASS: 3-task Slurm array + afterok merge = one-process run on all $n rows (except planning_s)"
