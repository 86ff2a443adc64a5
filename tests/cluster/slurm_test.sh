#!/bin/bash
# Runs scripts/cluster/slurm-submit.sh on a real one-node Slurm cluster
# (slurmctld, slurmd and munged from Debian, started here on 127.0.0.1 in a
# temporary folder and stopped at the end): 4 shards of a small run, one
# task killed mid-shard by a requeue and resumed, the dependent merge, and the
# merged dataset compared byte for byte with one `ldy generate` process.
#
#   tests/cluster/slurm_test.sh LDY SOURCE_DIR
#
# Exit 0: passed; 1: failed (the reason on stderr); 77: skipped (Slurm or
# munge is not installed: scripts/install-deps.sh installs them).
set -euo pipefail
ldy=$(realpath "$1")
src=$(realpath "$2")

for tool in munged munge slurmctld slurmd sbatch squeue scontrol; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "slurm_test: $tool is not installed (scripts/install-deps.sh installs slurmctld, slurmd," \
         "slurm-client and munge); skipped" >&2
    exit 77
  fi
done

fail() { echo "slurm_test: FAILED: $*" >&2; exit 1; }
t=$(mktemp -d "${TMPDIR:-/tmp}/ldy-slurm-test.XXXXXX")
chmod 755 "$t"
export SLURM_CONF=$t/slurm.conf
cleanup() {
  scontrol shutdown >/dev/null 2>&1 || true
  for pid_file in "$t/slurmctld.pid" "$t/slurmd.pid" "$t/munge/munged.pid"; do
    if [ -f "$pid_file" ]; then
      pid=$(cat "$pid_file")
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  if [ "${keep:-0}" = 1 ]; then echo "slurm_test: logs kept in $t" >&2; else rm -rf "$t"; fi
}
trap 'keep=1; cleanup' ERR
trap cleanup EXIT
keep=0

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# munge: a key of our own, its socket in the temporary folder.
mkdir -p "$t/munge" "$t/state" "$t/spool" "$t/log"
chmod 700 "$t/munge"
head -c 1024 /dev/urandom >"$t/munge/munge.key"
chmod 600 "$t/munge/munge.key"
munged --force --key-file="$t/munge/munge.key" --socket="$t/munge/munge.socket" \
  --pid-file="$t/munge/munged.pid" --seed-file="$t/munge/munged.seed" --log-file="$t/munge/munged.log" ||
  fail "munged did not start ($(tail -n 3 "$t/munge/munged.log" 2>/dev/null))"

user=$(id -un)
host=$(hostname -s)
cat >"$SLURM_CONF" <<CONF
ClusterName=ldytest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
AuthInfo=socket=$t/munge/munge.socket
CredType=cred/munge
SlurmUser=$user
SlurmdUser=$user
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/log/slurmctld.log
SlurmdLogFile=$t/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobRequeue=1
KillWait=5
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start ($(tail -n 3 "$t/log/slurmctld.log"))"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start ($(tail -n 3 "$t/log/slurmd.log"))"
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -qx idle && break
  sleep 0.2
done
sinfo -h -o %T | grep -qx idle || fail "the node did not come up: $(sinfo 2>&1; tail -n 5 "$t/log/slurmd.log")"

count_images() { { find "$1/JPEGImages" -name '*.jpg' 2>/dev/null || true; } | wc -l; }
job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
wait_done() {  # JOB TIMEOUT_S: until it left PENDING/RUNNING, its final state on stdout
  local end=$((SECONDS + $2)) state
  while :; do
    state=$(job_state "$1")
    case $state in PENDING | RUNNING | CONFIGURING | COMPLETING | REQUEUED | "") ;; *) echo "$state"; return 0 ;; esac
    [ $SECONDS -lt $end ] || { echo "TIMEOUT($state)"; return 0; }
    sleep 0.5
  done
}

# The run: 4 sequences of the default scene at 12 frames each (more with
# LDY_SLURM_TEST_SEQUENCES and LDY_SLURM_TEST_FRAMES, for timing).
scene=$src/scenes/default.yaml
run_args=(--sequences "${LDY_SLURM_TEST_SEQUENCES:-4}" --frames "${LDY_SLURM_TEST_FRAMES:-12}")
cd "$t"
start=$(date +%s%3N)
"$ldy" generate --scene "$scene" --seed 17 --out "$t/single" --threads "$(nproc)" --quiet "${run_args[@]}"
single_ms=$(($(date +%s%3N) - start))

start=$(date +%s%3N)
read -r array merge < <(LDY=$ldy SBATCH_CPUS_PER_TASK=1 "$src/scripts/cluster/slurm-submit.sh" \
                          "$scene" "$t/cluster" 17 4 "${run_args[@]}")
[ -n "$array" ] && [ -n "$merge" ] || fail "slurm-submit.sh printed no job ids"
[ "$(job_state "$merge")" = PENDING ] || fail "the merge job $merge is $(job_state "$merge"), not waiting"

# Kill task 1 in the middle of its shard: a requeue ends the running task
# (SIGTERM, then SIGKILL) and puts it back in the queue.
victim=${array}_1
for _ in $(seq 600); do
  n=$(count_images "$t/cluster/shard-1")
  [ "$n" -ge 1 ] && break
  sleep 0.05
done
[ "$n" -ge 1 ] || fail "shard 1 wrote no image in 30 s ($(squeue 2>&1))"
[ -f "$t/cluster/shard-1/manifest.json" ] && fail "shard 1 finished before it could be killed"
scontrol requeue "$victim" || fail "scontrol requeue $victim"
images_at_kill=$(count_images "$t/cluster/shard-1")
[ -f "$t/cluster/shard-1/.ldy-run.json" ] || fail "shard 1 was killed but is not marked unfinished"
# A requeued job waits 2 minutes before it may start again; start it now.
for _ in $(seq 50); do
  [ "$(job_state "$victim")" = PENDING ] && break
  sleep 0.2
done
scontrol update jobid="$victim" StartTime=now || fail "could not release $victim"

state=$(wait_done "$merge" 300)
cluster_ms=$(($(date +%s%3N) - start))
[ "$state" = COMPLETED ] || fail "merge job $merge ended $state: $(cat "$t"/cluster/ldy-merge-*.out 2>/dev/null)"
for i in 0 1 2 3; do
  s=$(job_state "${array}_$i")
  [ "$s" = COMPLETED ] || fail "task $i ended $s"
done
restarts=$(scontrol show job "$victim" | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p' | head -n 1)
[ "$restarts" = 1 ] || fail "task 1 restarted $restarts times, expected 1"
log1=$(cat "$t/cluster/ldy-generate-${array}_1.out")
[ "$(grep -c '^generate-shard: shard 1/4 into' <<<"$log1")" = 2 ] || fail "task 1 did not start twice: $log1"
grep -q 'restart 1' <<<"$log1" || fail "the second start of task 1 is not its restart: $log1"

# The merged dataset is byte-identical to the one-process run.
diff -r "$t/single" "$t/cluster/all" >"$t/diff.txt" 2>&1 || fail "merged dataset differs: $(head -n 20 "$t/diff.txt")"
"$ldy" validate "$t/cluster/all" >/dev/null || fail "ldy validate rejects the merged dataset"
grep -q 'merge-shards: done' "$t"/cluster/ldy-merge-*.out || fail "the merge job log has no end line"

# A task run a second time leaves its finished shard as it is.
before=$(cd "$t/cluster/shard-0" && find . -type f -exec sha256sum {} + | sort)
scontrol requeue "${array}_0" || fail "scontrol requeue of the finished task 0"
scontrol update jobid="${array}_0" StartTime=now >/dev/null 2>&1 || true
state=$(wait_done "${array}_0" 120)
[ "$state" = COMPLETED ] || fail "task 0 run again ended $state"
after=$(cd "$t/cluster/shard-0" && find . -type f -exec sha256sum {} + | sort)
[ "$before" = "$after" ] || fail "running task 0 again changed its shard"

# A task that fails (here: a scene file that does not exist) cancels the merge
# instead of leaving it waiting for ever.
read -r bad_array bad_merge < <(LDY=$ldy SBATCH_CPUS_PER_TASK=1 "$src/scripts/cluster/slurm-submit.sh" \
                                  "$t/missing.yaml" "$t/bad" 17 2 "${run_args[@]}")
state=$(wait_done "${bad_array}_0" 120)
[ "$state" = FAILED ] || fail "a task of a missing scene ended $state, not FAILED"
state=$(wait_done "$bad_merge" 120)
[ "$state" = CANCELLED ] || fail "the merge after a failed task is $state, not CANCELLED"
grep -q "missing.yaml" "$t"/bad/ldy-generate-"${bad_array}"_0.out ||
  fail "the failed task's log does not name the scene file: $(cat "$t"/bad/ldy-generate-"${bad_array}"_0.out)"
[ ! -e "$t/bad/all" ] || fail "the cancelled merge left $t/bad/all"

# Stress sweeps as an array, one sweep per task: each report is the one a
# single `ldy stress` gives (offline figures are deterministic).
stress_args=(--quick --frames 2 --methods kcf)
stress=$(LDY=$ldy LDY_SWEEPS="wind sun" sbatch --parsable --export=ALL --array=0-1 --cpus-per-task=1 \
         --output="$t/ldy-stress-%A_%a.out" "$src/scripts/cluster/slurm-stress.sbatch" "$t/stress" "${stress_args[@]}")
stress=${stress%%;*}
for i in 0 1; do
  state=$(wait_done "${stress}_$i" 120)
  [ "$state" = COMPLETED ] || fail "stress task $i ended $state: $(cat "$t/ldy-stress-${stress}_$i.out")"
done
for sweep in wind sun; do
  "$ldy" stress --sweeps "$sweep" --out "$t/stress-single/$sweep" --quiet "${stress_args[@]}"
  cmp "$t/stress-single/$sweep/stress.json" "$t/stress/$sweep/stress.json" ||
    fail "the $sweep sweep's stress.json differs from a single ldy stress"
done

files=$(find "$t/single" -type f | wc -l)
echo "slurm_test: passed: 4 shards + merge on one node; task 1 killed after $images_at_kill images," \
     "requeued, resumed; $files files byte-identical to one process."
echo "slurm_test: wall time: one process ${single_ms} ms; Slurm, 4 tasks of 1 CPU on $(nproc) CPUs, submit to merged ${cluster_ms} ms (with the kill and restart)"
