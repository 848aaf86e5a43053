#!/usr/bin/env bash
# Runs a sharded sweep on a real single-node Slurm cluster started here, and
# checks that it gives the unsharded sweep's table.
#
#   scripts/test-slurm.sh [BUILD_DIR]     (default build/; needs build/bin/riembez)
#
#  1. Installs Debian's slurm-wlm and munge if missing (apt-get, as
#     scripts/setup.sh does). Starts munged, slurmctld and slurmd by hand, as
#     root, with their own key, slurm.conf, ports, state, spool and logs, all
#     in one temporary folder: nothing in /etc/slurm, /etc/munge or /run is
#     read or written (SLURM_CONF and the daemons' options name the paths).
#     (On a machine whose init is systemd, installing Debian's munge starts
#     the system's own munge service: the package does that, and this
#     script neither uses nor stops it.)
#  2. Submits configs/sweep-N.yaml with scripts/slurm-array.sh as an 8-task
#     array (the shards go to the temporary folder: RIEMBEZ_SHARD_ROOT), and
#     meanwhile runs the same config unsharded.
#  3. Cancels task 1 once it has finished some cells (scancel), requeues it
#     (scontrol requeue) and checks that its --resume finished the shard
#     without redoing them (its meta.json: 2 invocations, those cells
#     skipped).
#  4. Checks that every task completed, merges the shards (riembez merge)
#     and compares the merged tables with the unsharded ones in every column
#     but the timings (scripts/compare_results.py).
#
# Every daemon it started is stopped by its pid on exit, failure or
# interrupt included; the temporary folder is removed after a pass and kept
# (its path printed) after a failure, for its logs. RIEMBEZ_SLURM_KEEP=1
# keeps it after a pass too.
#
# Exit status: 0 pass, 1 a failure or mismatch, 2 bad usage, 77 skipped (not
# root, or slurm-wlm and munge cannot be installed): ctest's
# SKIP_RETURN_CODE.
set -euo pipefail

readonly SKIP=77
readonly TASKS=8
readonly VICTIM=1  # the array task that is cancelled and requeued
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
config="$here/configs/sweep-N.yaml"
name=$(basename "$config" .yaml)
job_timeout=${RIEMBEZ_SLURM_TIMEOUT:-1800}  # seconds to wait for the array

log() { printf 'test-slurm: [%3ds] %s\n' "$SECONDS" "$*" >&2; }
usage() {
  echo "test-slurm: $1" >&2
  echo "usage: scripts/test-slurm.sh [BUILD_DIR]   (BUILD_DIR default: build; it must hold bin/riembez)" >&2
  exit 2
}
skip() {
  echo "test-slurm: SKIPPED: $1" >&2
  exit "$SKIP"
}
fail() {
  echo "test-slurm: FAILED: $1" >&2
  exit 1
}

[ $# -le 1 ] || usage "expected at most one argument, the build folder (got $#)"
build_arg=${1:-$here/build}
[ -d "$build_arg" ] || usage "$build_arg: no such build folder"
build=$(cd "$build_arg" && pwd)
riembez=$build/bin/riembez
[ -x "$riembez" ] || usage "$riembez: no riembez binary (build first: scripts/build.sh)"
[[ "$job_timeout" =~ ^[0-9]+$ ]] || usage "RIEMBEZ_SLURM_TIMEOUT=$job_timeout: not a number of seconds"

[ "$(id -u)" -eq 0 ] || skip "needs root: it starts munged, slurmctld and slurmd itself"

# --- the packages ----------------------------------------------------------
packages=(slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  if ! { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; }; then
    skip "could not install ${missing[*]} with apt-get"
  fi
fi
for tool in munged slurmctld slurmd sbatch sinfo squeue scontrol scancel; do
  command -v "$tool" >/dev/null || skip "$tool not found after installing ${packages[*]}"
done

# --- the temporary folder and the clean-up -----------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/riembez-slurm.XXXXXX")
# munged refuses a socket whose folders are not searchable by everyone.
chmod 755 "$tmp"
mkdir -p "$tmp"/{etc,munge,munge-key,state,spool,log,run,jobs,shards}
chmod 700 "$tmp/munge-key"
export SLURM_CONF=$tmp/etc/slurm.conf

munged_pid="" slurmctld_pid="" slurmd_pid="" reference_pid="" jobid=""

stop_pid() {  # NAME PID: TERM, up to 15 s to exit, then KILL; reaps it
  local what=$1 pid=$2
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 1 150); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    log "$what (pid $pid) did not stop on TERM: KILL"
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}

# The processes this run's jobs may have left: the batch scripts slurmd
# runs from its spool folder, and riembez runs writing into the temporary
# folder (this binary, with the folder on its command line). Nothing else
# is matched, so that a shell or a `tail` looking at the folder is left
# alone. The folder must be mktemp's (an empty or short name would match
# more), and the patterns reach grep on its standard input, so that grep
# does not match its own command line.
leftover_pids() {
  [[ "$tmp" == /*/riembez-slurm.?????? && -d "$tmp" ]] || return 0
  local f pid exe binary
  binary=$(readlink -f "$riembez")
  for f in $(grep -laF -f - /proc/[0-9]*/cmdline 2>/dev/null <<<"$tmp/"); do
    pid=${f#/proc/}
    pid=${pid%%/*}
    [[ "$pid" =~ ^[0-9]+$ ]] && [ "$pid" -gt 1 ] && [ "$pid" != "$$" ] || continue
    exe=$(readlink "/proc/$pid/exe" 2>/dev/null) || continue
    if [ "$exe" = "$binary" ] || tr '\0' '\n' 2>/dev/null <"/proc/$pid/cmdline" | grep -q "^${tmp//./\\.}/spool/"; then
      echo "$pid"
    fi
  done
}

cleanup() {
  local rc=$?
  set +e
  if [ -n "$jobid" ] && [ -n "$slurmctld_pid" ] && kill -0 "$slurmctld_pid" 2>/dev/null; then
    if [ -n "$(squeue -h -j "$jobid" 2>/dev/null)" ]; then
      scancel "$jobid" 2>/dev/null
      for _ in $(seq 1 60); do
        [ -z "$(squeue -h -j "$jobid" 2>/dev/null)" ] && break
        sleep 0.5
      done
    fi
  fi
  stop_pid "the unsharded run" "$reference_pid"
  stop_pid slurmd "$slurmd_pid"
  stop_pid slurmctld "$slurmctld_pid"
  stop_pid munged "$munged_pid"
  # A job process that outlived the daemons (none should: the array is
  # cancelled and waited for first) is stopped by its pid.
  local pid leftovers
  leftovers=$(leftover_pids)
  if [ "$(wc -w <<<"$leftovers")" -gt 32 ]; then
    log "not stopping $(wc -w <<<"$leftovers") processes that seem to be left over: too many to be this run's"
    leftovers=""
  fi
  for pid in $leftovers; do
    log "stopping a leftover job process $pid: $(tr '\0' ' ' 2>/dev/null <"/proc/$pid/cmdline")"
    kill -KILL "$pid" 2>/dev/null
  done
  if [ "$rc" -eq 0 ] && [ "${RIEMBEZ_SLURM_KEEP:-0}" != "1" ]; then
    rm -rf "$tmp"
  else
    log "kept $tmp (daemon logs in log/, job output in jobs/, shards in shards/)"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

show_logs() {
  local f
  for f in "$tmp"/log/*.log; do
    echo "---- $f (last lines)" >&2
    tail -n 15 "$f" >&2
  done
}
alive_or_fail() {
  local what pid
  for what in munged slurmctld slurmd; do
    pid=${what}_pid
    if ! kill -0 "${!pid}" 2>/dev/null; then
      show_logs
      fail "$what exited (its log is above)"
    fi
  done
}

# --- the cluster --------------------------------------------------------------
dd if=/dev/urandom of="$tmp/munge-key/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge-key/munge.key"
socket=$tmp/munge/munge.socket
munged -F --socket="$socket" --key-file="$tmp/munge-key/munge.key" \
  --pid-file="$tmp/run/munged.pid" --seed-file="$tmp/munge/munged.seed" \
  --log-file="$tmp/log/munged.file.log" >"$tmp/log/munged.log" 2>&1 &
munged_pid=$!

# The node as slurmd sees it (CPUs, sockets, cores, memory), first line only.
node_line=$(slurmd -C | head -n 1 | sed 's/ *UpTime=.*//')
node=$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' <<<"$node_line")
cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node_line")
[ -n "$node" ] && [ -n "$cpus" ] || fail "cannot read the node from slurmd -C: $node_line"
# Two free TCP ports, so that no other Slurm on this machine is reached.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

: >"$tmp/etc/plugstack.conf"
cat >"$SLURM_CONF" <<EOF
# A one-node cluster for scripts/test-slurm.sh; every path in $tmp.
ClusterName=riembez-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start
# again (default 120 s); the scheduler passes every 2 s instead of 60 and 30.
AuthInfo=socket=$socket,cred_expire=10
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2,bf_interval=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
PlugStackConfig=$tmp/etc/plugstack.conf
MailProg=/bin/true
# No cgroups: processes are tracked by their parents, tasks not confined.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
# Finished jobs stay visible to scontrol until the checks have read them.
MinJobAge=3600
KillWait=5
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=riembez-test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

for _ in $(seq 1 50); do
  [ -S "$socket" ] && break
  kill -0 "$munged_pid" 2>/dev/null || break
  sleep 0.1
done
[ -S "$socket" ] || { show_logs; fail "munged did not create its socket"; }
slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.stderr.log" 2>&1 &
slurmctld_pid=$!
slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/log/slurmd.stderr.log" 2>&1 &
slurmd_pid=$!
log "started munged ($munged_pid), slurmctld ($slurmctld_pid, port $ctld_port), slurmd ($slurmd_pid, port $slurmd_port) in $tmp"

state=""
for _ in $(seq 1 120); do
  alive_or_fail
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || { show_logs; fail "node $node is '$state', not idle, after 120 s"; }
log "node $node idle ($cpus CPUs)"

# --- the unsharded reference, alongside ------------------------------------------
"$riembez" run "$config" --out "$tmp/unsharded" --jobs 2 --quiet >"$tmp/log/unsharded.log" 2>&1 &
reference_pid=$!

# --- the array ------------------------------------------------------------------
shards=$tmp/shards/$name.shards
[ -e "$here/results/$name.shards" ] && before_results=yes || before_results=no
# One CPU per task (the script asks for 4) so that the tasks fit any node,
# this one included; the output goes to the temporary folder.
submitted=$(cd "$tmp/jobs" && RIEMBEZ="$riembez" RIEMBEZ_SHARD_ROOT="$tmp/shards" \
  sbatch --parsable --array="1-$TASKS" --cpus-per-task=1 --chdir="$tmp/jobs" \
    --output="$tmp/jobs/slurm-%A_%a.out" "$here/scripts/slurm-array.sh" "$config")
jobid=${submitted%%;*}
[[ "$jobid" =~ ^[0-9]+$ ]] || fail "sbatch printed '$submitted', not a job id"
log "submitted array job $jobid ($TASKS tasks, $config)"

task_state() {  # TASK -> its JobState
  scontrol show job -o "${jobid}_$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1
}
cells_done() {  # shard folder -> finished cell files
  find "$1/cells" -maxdepth 1 -name '*.csv' ! -name '*.conv.csv' 2>/dev/null | wc -l
}

# Cancel the victim mid-run: once it is running and has finished a cell.
victim_dir=$shards/$VICTIM-of-$TASKS
for _ in $(seq 1 $((job_timeout * 5))); do
  [ "$(task_state $VICTIM)" = RUNNING ] && [ "$(cells_done "$victim_dir")" -ge 1 ] && break
  sleep 0.2
done
[ "$(task_state $VICTIM)" = RUNNING ] || fail "task $VICTIM is '$(task_state $VICTIM)', never seen running with a finished cell"
scancel "${jobid}_$VICTIM"
for _ in $(seq 1 300); do
  [ "$(task_state $VICTIM)" = CANCELLED ] && break
  sleep 0.1
done
[ "$(task_state $VICTIM)" = CANCELLED ] || fail "task $VICTIM is '$(task_state $VICTIM)' after scancel"
before=$(cells_done "$victim_dir")
shard_cells=$(awk -F, -v m="$TASKS" -v k="$VICTIM" 'NR > 1 && $1 % m == k - 1' "$victim_dir/cells.csv" | wc -l)
[ "$shard_cells" -gt 0 ] || fail "no cells planned for shard $VICTIM/$TASKS in $victim_dir/cells.csv"
[ "$before" -lt "$shard_cells" ] ||
  fail "task $VICTIM had finished all its $shard_cells cells before it was cancelled: nothing left to resume"
log "cancelled task $VICTIM with $before of its $shard_cells cells done; requeueing it"
scontrol requeue "${jobid}_$VICTIM"

# Wait for the whole array.
deadline=$((SECONDS + job_timeout))
while [ -n "$(squeue -h -j "$jobid" 2>/dev/null)" ]; do
  alive_or_fail
  [ "$SECONDS" -lt "$deadline" ] || fail "the array is still running after ${job_timeout} s (RIEMBEZ_SLURM_TIMEOUT)"
  sleep 1
done
log "array job $jobid finished"

# --- the checks -----------------------------------------------------------------
for k in $(seq 1 "$TASKS"); do
  line=$(scontrol show job -o "${jobid}_$k")
  st=$(sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' <<<"$line")
  ec=$(sed -n 's/.* ExitCode=\([0-9:]*\).*/\1/p' <<<"$line")
  if [ "$st" != COMPLETED ] || [ "$ec" != "0:0" ]; then
    cat "$tmp/jobs/slurm-${jobid}_$k.out" >&2 2>/dev/null || true
    fail "task $k ended $st with exit code $ec (its output is above)"
  fi
done
restarts=$(scontrol show job -o "${jobid}_$VICTIM" | sed -n 's/.* Restarts=\([0-9]*\).*/\1/p')
[ "$restarts" = 1 ] || fail "task $VICTIM was restarted '$restarts' times, expected 1"

# The requeued task resumed: a second invocation that skipped the cells the
# first one had finished and ran the rest.
/usr/bin/python3 - "$victim_dir/meta.json" "$before" "$shard_cells" <<'EOF' || fail "task $VICTIM's shard was not resumed as it should"
import json, sys
meta = json.load(open(sys.argv[1]))
before, planned = int(sys.argv[2]), int(sys.argv[3])
cells = meta["cells"]
problems = []
if meta.get("status") != "complete":
    problems.append(f"status {meta.get('status')!r}")
if meta.get("invocations") != 2:
    problems.append(f"{meta.get('invocations')} invocations, expected 2")
if cells.get("skipped") != before or cells.get("run_now") != planned - before or cells.get("done") != planned:
    problems.append(f"cells {cells}, expected skipped {before}, run_now {planned - before}, done {planned}")
for p in problems:
    print(f"test-slurm: {sys.argv[1]}: {p}", file=sys.stderr)
sys.exit(1 if problems else 0)
EOF

if ! wait "$reference_pid"; then
  reference_pid=""
  cat "$tmp/log/unsharded.log" >&2
  fail "the unsharded run failed (its output is above)"
fi
reference_pid=""
log "unsharded run finished"

dirs=("$shards"/*-of-"$TASKS")
[ ${#dirs[@]} -eq "$TASKS" ] || fail "expected $TASKS shard folders in $shards, found ${#dirs[@]}"
"$riembez" merge "$tmp/merged" "${dirs[@]}" >"$tmp/log/merge.log" 2>&1 ||
  { cat "$tmp/log/merge.log" >&2; fail "riembez merge failed (its output is above)"; }
/usr/bin/python3 "$here/scripts/compare_results.py" "$tmp/unsharded" "$tmp/merged" ||
  fail "the merged shards differ from the unsharded run"
if [ "$before_results" = no ] && [ -e "$here/results/$name.shards" ]; then
  fail "shards were written into $here/results/$name.shards, not into the temporary folder"
fi
log "PASSED: $TASKS shards on Slurm (task $VICTIM cancelled after $before cells, requeued, resumed) merge to the unsharded table"
