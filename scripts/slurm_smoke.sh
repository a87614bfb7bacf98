#!/usr/bin/env bash
# The README's cluster recipe run for real (issue 25 item 10): a single-node Slurm cluster
# (Debian's slurm-wlm and munge) stood up in a temp folder on this machine, a manifest's
# `repro plan --commands` submitted as one `sbatch --array` job, and the lock `repro run` then
# makes of the jobs' runs compared with the lock of the same runs made locally by `repro run`:
# they must lock the same bytes.
#
#   scripts/slurm_smoke.sh [MANIFEST [PROFILE]]     (default experiments/table6.yaml smoke)
#
# Needs root (it starts munged, slurmctld and slurmd) and installs slurm-wlm and munge with apt
# where they are missing; exits 3, saying why, where it cannot. Everything it starts is stopped
# on exit; it writes only under a temp folder. Prints `slurm: same lock` and exits 0 when the
# two locks agree.
set -euo pipefail
cd "$(dirname "$0")/.."
manifest=${1:-experiments/table6.yaml}
profile=${2:-smoke}
bin=${REPRO:-target/release/repro}
[ -x "$bin" ] || cargo build --release --quiet
bin=$(realpath "$bin")

# Exit status 3: this machine cannot run the cluster (not root, or the packages cannot be had).
[ "$(id -u)" = 0 ] || { echo "slurm: needs root to start munged, slurmctld and slurmd" >&2; exit 3; }
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge > /dev/null \
    || { echo "slurm: apt-get could not install slurm-wlm and munge" >&2; exit 3; }
fi

tmp=$(mktemp -d)
# The folder is spliced into the jobs' command line: plain characters only (issue 38: a TMPDIR
# holding `$(…)` ran it).
[[ $tmp =~ ^[A-Za-z0-9/._-]+$ ]] || { echo "slurm: temporary folder $tmp: only letters, digits and /._- may be spliced into a job" >&2; rm -rf "$tmp"; exit 2; }
pids=()
stop() {
  scancel --quiet --user=root 2> /dev/null || true
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  # The daemons are not this shell's children: wait until each is gone before removing their
  # folders.
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.2; done
  done
  rm -rf "$tmp"
}
trap stop EXIT

# munge: a key of our own, its socket in the temp folder.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
dd if=/dev/urandom of="$tmp/munge/key" bs=1024 count=1 status=none
chmod 700 "$tmp/munge"
chmod 400 "$tmp/munge/key"
munged --force --key-file="$tmp/munge/key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/pid" --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed"
pids+=("$(cat "$tmp/munge/pid")")

node=$(hostname -s)
cpus=$(nproc)
cat > "$tmp/slurm.conf" << EOF
ClusterName=repro
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -i
slurmd
sleep 2
pids+=("$(cat "$tmp/slurmctld.pid")" "$(cat "$tmp/slurmd.pid")")
for _ in $(seq 30); do
  sinfo --noheader --responding -o %t 2> /dev/null | grep -q idle && break
  sleep 1
done
sinfo --noheader --responding -o %t | grep -q idle || { echo "slurm: the node never came up" >&2; cat "$tmp/log/"*.log >&2; exit 1; }

# The cluster's way: one job per command, each writing only its own run folder.
mkdir -p "$tmp/cluster" "$tmp/local"
"$bin" plan "$manifest" --profile "$profile" --results "$tmp/cluster" --commands > "$tmp/runs.txt"
jobs=$(wc -l < "$tmp/runs.txt")
start=$(date +%s)
mkdir -p "$tmp/bin"
ln -s "$bin" "$tmp/bin/repro"
PATH=$tmp/bin:$PATH sbatch --quiet --wait --array=1-"$jobs" --cpus-per-task=1 \
  --output="$tmp/log/job-%a.out" --chdir="$PWD" \
  --wrap "sh -c \"\$(sed -n \${SLURM_ARRAY_TASK_ID}p $tmp/runs.txt)\""
echo "slurm: $jobs array tasks done in $(( $(date +%s) - start )) s"
# Back on the head node: `repro run --adopt` adopts the jobs' runs (checking each) and locks them
# (marked adopted; compare-lock compares artifacts, not the marks).
adopted=$("$bin" run "$manifest" --profile "$profile" --results "$tmp/cluster" --adopt 2>&1 | grep -E '^[0-9]+ made, ' | tail -n 1)
echo "$adopted"
# The jobs made every run: the head node only adopts and locks them, it makes none.
[[ $adopted == "0 made, "* ]] || { echo "slurm: the head node made runs itself; the jobs did not make them" >&2; exit 1; }
# The same manifest made here, one job.
"$bin" run "$manifest" --profile "$profile" --results "$tmp/local" 2>&1 | grep -E '^[0-9]+ made, ' | tail -n 1
"$bin" compare-lock "$tmp/local/$profile" "$tmp/cluster/$profile"
echo "slurm: same lock"
