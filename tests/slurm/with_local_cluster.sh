#!/usr/bin/env bash
# Runs COMMAND [ARGS...] against a throwaway one-node Slurm cluster (munged,
# slurmctld, slurmd) on loopback inside a private temp dir, then tears the
# cluster down whatever happens and exits with COMMAND's status.
#
#   tests/slurm/with_local_cluster.sh COMMAND [ARGS...]
#
# COMMAND sees SLURM_CONF (the generated slurm.conf, which also points the
# clients at the private munge socket) and LOCAL_SLURM_DIR (the temp dir).
# KEEP_CLUSTER_DIR=1 keeps the temp dir (logs, state) for debugging.
# Needs root and the Debian packages slurm-wlm and munge. No systemd, no
# cgroups, no accounting database; /etc/munge and /etc/slurm are not used.
set -euo pipefail

log() { printf 'local slurm: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

if [[ $# -eq 0 ]]; then
  echo "usage: $0 COMMAND [ARGS...]" >&2
  exit 2
fi
[[ $(id -u) -eq 0 ]] || die "must run as root (the daemons run as SlurmUser=root)"

# The daemons live in sbin, which a non-login PATH may lack.
export PATH="$PATH:/usr/sbin:/sbin"
for tool in mungekey munged slurmctld slurmd sinfo squeue scancel getent setsid timeout; do
  command -v "$tool" >/dev/null || die "$tool not found (apt-get install slurm-wlm munge)"
done

# Variables from an enclosing Slurm job or a user's shell (SLURM_CONF,
# SBATCH_PARTITION, ...) would point the clients elsewhere.
while read -r var; do unset "$var"; done < <(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN|SQUEUE|SINFO|SCANCEL)_' || true)

started=$(date +%s)
dir=""
ctld_pid="" cmd_pid="" watchdog_pid=""

# Sends TERM, waits up to 5 s, then KILLs whatever is still alive.
# shellcheck disable=SC2317 # only reached from the EXIT trap
stop_pids() {
  local pid alive i
  (($#)) || return 0
  for pid in "$@"; do kill -TERM "$pid" 2>/dev/null || true; done
  for ((i = 0; i < 50; i++)); do
    alive=0
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for pid in "$@"; do kill -KILL "$pid" 2>/dev/null || true; done
  for pid in "$@"; do wait "$pid" 2>/dev/null || true; done
}

# Every process of this cluster (daemons, slurmstepd, job tasks, COMMAND)
# inherits SLURM_CONF=<our conf>: the one mark that survives reparenting to
# init. Prints their pids, except the harness and the caller ($1).
cluster_pids() {
  local p e
  for p in /proc/[0-9]*; do
    p=${p#/proc/}
    [[ $p == "$$" || $p == "$1" ]] && continue
    # Builtins only: a grep per process costs ~10 ms each.
    while IFS= read -r -d '' e; do
      [[ $e == "SLURM_CONF=$SLURM_CONF" ]] && { echo "$p"; break; }
    done 2>/dev/null <"/proc/$p/environ" || true # gone, or unreadable (pid 1)
  done
  return 0
}

# slurmctld/slurmd stderr (*.out) only matters when their log never got written.
dump_logs() {
  local name f
  for name in munged slurmctld slurmd; do
    f=$dir/log/$name.log
    [[ -s $f ]] || f=$dir/log/$name.out
    [[ -s $f ]] || continue
    log "---- tail of $f ----"
    tail -n 25 "$f" >&2
  done
}

# shellcheck disable=SC2317 # invoked by the EXIT trap
teardown() {
  local rc=$? i pids
  set +e
  # A second Ctrl-C or a hangup must not cut the cleanup short.
  trap '' INT TERM HUP
  trap - EXIT
  [[ -n $cmd_pid ]] && stop_pids "$cmd_pid"
  if [[ -n $ctld_pid ]] && kill -0 "$ctld_pid" 2>/dev/null; then
    # Cancel first so slurmstepd kills the job tasks while slurmd is still up.
    timeout 10 scancel --quiet --partition=local 2>/dev/null
    for ((i = 0; i < 50; i++)); do
      [[ -z $(timeout 5 squeue -h -o %i 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  if [[ -n $dir ]]; then
    [[ -n $watchdog_pid ]] && kill -KILL "$watchdog_pid" 2>/dev/null
    # Daemons, then leftovers (slurmstepd and job tasks outlive slurmd, and the
    # watchdog's last sleep).
    mapfile -t pids < <(cluster_pids "$$")
    stop_pids "${pids[@]}"
    if [[ ${KEEP_CLUSTER_DIR:-0} == 1 ]]; then
      log "kept $dir"
    else
      rm -rf "$dir"
    fi
  fi
  log "torn down after $(($(date +%s) - started)) s (exit $rc)"
  exit "$rc"
}
trap teardown EXIT
trap 'log "interrupted"; exit 130' INT
trap 'log "terminated"; exit 143' TERM
trap 'log "hung up"; exit 129' HUP

# Unix socket paths (munge, slurmstepd) are limited to 108 bytes: keep dir short.
base=${TMPDIR:-/tmp}
((${#base} <= 40)) || base=/tmp
dir=$(mktemp -d "$base/slurm.XXXXXX")
chmod 0755 "$dir" # munged warns unless the socket's directories are searchable
mkdir -p "$dir"/{munge,state,spool,log}
chmod 0755 "$dir/munge"
export LOCAL_SLURM_DIR=$dir
# Exported before anything starts so that every cluster process carries it.
export SLURM_CONF=$dir/slurm.conf

# Traps do not run when the harness is SIGKILLed (e.g. by a test timeout):
# a detached watchdog then kills what is left and removes the dir.
watchdog() {
  local me=$BASHPID pids
  set +e
  trap - EXIT INT TERM HUP
  while kill -0 "$$" 2>/dev/null; do sleep 1; done
  mapfile -t pids < <(cluster_pids "$me")
  ((${#pids[@]})) && kill -KILL "${pids[@]}"
  [[ ${KEEP_CLUSTER_DIR:-0} == 1 ]] || rm -rf "$dir"
}
(watchdog </dev/null >/dev/null 2>&1 & echo $! >"$dir/watchdog.pid")
watchdog_pid=$(<"$dir/watchdog.pid")

# A random TCP port nothing uses yet; random so parallel harnesses rarely meet.
taken_ports=" "
free_port() {
  local port hex
  while :; do
    port=$((20000 + (RANDOM * 32768 + RANDOM) % 40000))
    [[ $taken_ports == *" $port "* ]] && continue
    printf -v hex ':%04X ' "$port"
    grep -qF "$hex" /proc/net/tcp /proc/net/tcp6 2>/dev/null && continue
    (: <"/dev/tcp/127.0.0.1/$port") 2>/dev/null && continue
    taken_ports+="$port "
    echo "$port"
    return
  done
}

# --- munge: private key and socket; a system munged (if any) is left alone.
key=$dir/munge/munge.key
socket=$dir/munge/munge.socket
mungekey --create --keyfile="$key" 2>/dev/null ||
  dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 0400 "$key"
# --force turns munged's path-permission checks (a TMPDIR with odd modes) from
# fatal errors into warnings.
setsid munged --foreground --force --origin=127.0.0.1 \
  --key-file="$key" --socket="$socket" \
  --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
  </dev/null >"$dir/log/munged.log" 2>&1 & # --foreground logs to stderr
munged_pid=$!
for ((i = 0; i < 100; i++)); do
  [[ -S $socket ]] && break
  kill -0 "$munged_pid" 2>/dev/null || { dump_logs; die "munged exited"; }
  sleep 0.1
done
[[ -S $socket ]] || { dump_logs; die "munged socket did not appear in 10 s"; }
log "munged up"

# --- slurm.conf
host=$(uname -n)
host=${host%%.*} # slurmctld only starts on the host named in SlurmctldHost
# NoCtldInAddrAny/NoInAddrAny bind to what the hostname resolves to, so they
# keep the daemons off other interfaces only where that is loopback (a CI
# container's hostname often resolves to its bridge address: bind fails there).
comm_params="# hostname does not resolve to loopback: daemons listen on all addresses"
addr=$(getent ahostsv4 "$host" 2>/dev/null | awk 'NR == 1 { print $1 }' || true)
[[ $addr == 127.* ]] && comm_params="CommunicationParameters=NoCtldInAddrAny,NoInAddrAny"
ctld_port=$(free_port)
slurmd_port=$(free_port)
cat >"$SLURM_CONF" <<EOF
ClusterName=local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
$comm_params
SlurmUser=root
SlurmdUser=root
# Daemons and clients (which read this file via SLURM_CONF) use our munged.
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$dir/plugstack.conf
MailProg=/bin/true
# No cgroups, no accounting: works without systemd or cgroup delegation.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# Short scheduler loops start array tasks and dependent jobs within ~2 s.
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2,bf_interval=2
# A job whose afterok can never hold is cancelled, not left pending forever
# (which would hang an sbatch --wait on it until the test times out).
DependencyParameters=kill_invalid_depend
ReturnToService=2
SlurmctldTimeout=10
SlurmdTimeout=30
MessageTimeout=10
InactiveLimit=0
KillWait=2
Waittime=0
# sbatch --wait polls after 2 s, then 4x longer each time (up to 32 s) while
# that stays under MinJobAge/2: 16 keeps it at every 8 s (the default 300 would
# poll at 2, 10, 42, 74... s). Finished jobs stay visible to scontrol/squeue
# this long (there is no accounting to ask afterwards).
MinJobAge=16
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) RealMemory=256 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
: >"$dir/plugstack.conf" # keeps Debian's /etc/slurm/plugstack.conf out

# --- daemons: -D in background jobs, so their pids are ours and a process-tree
# kill of the harness reaches them; setsid keeps a terminal's Ctrl-C (meant for
# the harness, which then cancels the jobs first) away from them.
setsid slurmctld -D -i -f "$SLURM_CONF" </dev/null >"$dir/log/slurmctld.out" 2>&1 &
ctld_pid=$!
setsid slurmd -D -N "$host" -f "$SLURM_CONF" </dev/null >"$dir/log/slurmd.out" 2>&1 &
slurmd_pid=$!

state=""
for ((i = 0; i < 120; i++)); do
  for pid in "$ctld_pid" "$slurmd_pid" "$munged_pid"; do
    kill -0 "$pid" 2>/dev/null || { dump_logs; die "a daemon exited during startup (logs above)"; }
  done
  state=$(timeout 5 sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [[ $state == idle ]] && break
  sleep 0.5
done
if [[ $state != idle ]]; then
  dump_logs
  die "node $host not idle after 60 s (state: ${state:-no answer})"
fi
log "node $host idle after $(($(date +%s) - started)) s (ports $ctld_port, $slurmd_port; $dir)"

# In the background so INT/TERM traps run at once; stdin stays the caller's.
set +e
"$@" <&0 &
cmd_pid=$!
wait "$cmd_pid"
rc=$?
cmd_pid=""
set -e
exit "$rc"
