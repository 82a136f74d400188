#!/usr/bin/env bash
# A one-machine Slurm cluster for forage's cluster tests (and for trying the
# job scripts in tools/cluster/ before a real cluster):
#
#   bash tools/cluster/local_slurm.sh start    install what is missing, write the
#                                              configuration, start the daemons,
#                                              wait until the node is idle
#   bash tools/cluster/local_slurm.sh status   exit 0 when the cluster answers
#   bash tools/cluster/local_slurm.sh stop     cancel every job, stop the daemons
#   bash tools/cluster/local_slurm.sh env      print the SLURM_CONF line to export
#
# Everything lives in one private directory, FORAGE_SLURM_DIR (default
# /tmp/forage-slurm): slurm.conf, its own munge key and socket, state, spool
# and logs. Nothing under /etc is changed, so the clients (sbatch, srun,
# scontrol) find this cluster through SLURM_CONF=$FORAGE_SLURM_DIR/slurm.conf,
# and a Slurm already on the machine is not disturbed (other ports:
# FORAGE_SLURM_PORT, default 16817, and the next one). The daemons are started
# directly, not through systemd, so it works in a container; it must run as
# root (slurmd starts jobs as their user). Running `start` twice does nothing
# the second time; `stop` on a stopped cluster does nothing.
#
# This machine's CPUs are one node (as `slurmd -C` reports them). KillWait is
# 10 s here instead of Slurm's default 30 s so that the tests of time limits
# and cancellation take less time; forage's behaviour does not depend on it
# (on SIGTERM it stops within about a second).
set -euo pipefail

dir=${FORAGE_SLURM_DIR:-/tmp/forage-slurm}
port=${FORAGE_SLURM_PORT:-16817}
kill_wait=${FORAGE_SLURM_KILL_WAIT:-10}
conf=$dir/slurm.conf
export SLURM_CONF=$conf

say() { echo "local_slurm: $*"; }
die() {
  echo "local_slurm: error: $*" >&2
  exit 1
}

# The packages: the daemons, the clients, munge, and Slurm's PMIx plugin
# (in slurm-wlm-basic-plugins) beside Open MPI, which Debian builds against
# the same PMIx library (libpmix2).
packages=(slurmctld slurmd slurm-client munge slurm-wlm-basic-plugins libpmix2 openmpi-bin)

install_missing() {
  local missing=() package
  for package in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
  done
  ((${#missing[@]})) || return 0
  say "installing ${missing[*]}"
  apt-get update -qq
  # The packages' own start scripts are refused where there is no init
  # system (policy-rc.d); this script starts its own daemons anyway.
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends \
    "${missing[@]}" > "$dir/apt.log" 2>&1 || {
    cat "$dir/apt.log" >&2
    die "apt-get install failed"
  }
}

pid_alive() { [[ -f $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

running() {
  pid_alive "$dir/munged.pid" && pid_alive "$dir/slurmctld.pid" && pid_alive "$dir/slurmd.pid" &&
    scontrol ping 2>/dev/null | grep -q "is UP"
}

node_state() { sinfo -h -N -o "%t" 2>/dev/null | head -n 1; }

write_configuration() {
  local host node_line
  host=$(hostname -s)
  # "NodeName=HOST CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ThreadsPerCore=1 RealMemory=..."
  node_line=$(slurmd -C | head -n 1)
  [[ $node_line == NodeName=* ]] || die "slurmd -C did not describe this machine: $node_line"
  cat > "$conf" << EOF
# Written by tools/cluster/local_slurm.sh: this machine as a one-node cluster.
ClusterName=forage-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket.2
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups (a container may not offer them): processes are tracked through
# their parents, tasks are bound to their CPUs by sched_setaffinity.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# SIGTERM at the time limit, on scancel and on requeue; SIGKILL this many
# seconds later.
KillWait=$kill_wait
# Finished jobs stay visible to scontrol for 10 minutes (the tests read their state).
MinJobAge=600
JobRequeue=1
ReturnToService=2
SlurmdTimeout=120
InactiveLimit=0
$node_line State=UNKNOWN NodeAddr=127.0.0.1
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  # Slurm's PMIx plugin gives each step a directory named after its job and
  # step ids, /tmp/spmix_appdir_UID_JOB.STEP by default, and leaves it behind
  # when the step is killed with its daemons. `start` begins the job ids at 1
  # again, so a later job of the same id found it, failed to launch its tasks
  # ("task 0 launch failed: Unspecified error") and, as srun of Slurm 22.05
  # still exits 0 then, ended COMPLETED without forage having run. Here they
  # live in the private directory and go with the state.
  cat > "$dir/mpi.conf" << EOF
# Written by tools/cluster/local_slurm.sh (see there).
PMIxCliTmpDirBase=$dir/pmix
EOF
}

start_munge() {
  mkdir -p "$dir/munge"
  chmod 0700 "$dir/munge"
  if [[ ! -s $dir/munge/munge.key ]]; then
    if command -v mungekey > /dev/null; then
      mungekey --create --keyfile="$dir/munge/munge.key"
    else
      dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    fi
    chmod 0400 "$dir/munge/munge.key"
  fi
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket.2" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "run it as root (slurmd must be able to start jobs as their user)"
  mkdir -p "$dir"
  chmod 0755 "$dir"
  install_missing
  if running; then
    say "already running (SLURM_CONF=$conf)"
    wait_idle
    return
  fi
  stop_daemons  # whatever is left of an earlier start
  rm -rf "$dir/state" "$dir/spool" "$dir/pmix"
  mkdir -p "$dir/state" "$dir/spool" "$dir/pmix" "$dir/log"
  write_configuration
  start_munge
  slurmctld -f "$conf"
  slurmd -f "$conf"
  wait_idle
  say "running: $(sinfo -h -N -o '%N %c CPUs %t') (export SLURM_CONF=$conf)"
}

wait_idle() {
  local state="" tries
  for ((tries = 0; tries < 60; ++tries)); do
    state=$(node_state)
    [[ $state == idle ]] && return 0
    # A node that registered while the controller thought it down comes back.
    if [[ $state == down* || $state == drain* ]]; then
      scontrol update nodename="$(hostname -s)" state=resume 2> /dev/null || true
    fi
    sleep 1
  done
  echo "local_slurm: the node did not become idle (state '${state:-none}'); logs in $dir/log:" >&2
  tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
  exit 1
}

stop_daemon() {
  local pid_file=$1 pid tries
  pid_alive "$pid_file" || {
    rm -f "$pid_file"
    return 0
  }
  pid=$(cat "$pid_file")
  kill -TERM "$pid" 2> /dev/null || true
  for ((tries = 0; tries < 100; ++tries)); do
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  kill -0 "$pid" 2> /dev/null && kill -KILL "$pid" 2> /dev/null || true
  rm -f "$pid_file"
}

stop_daemons() {
  stop_daemon "$dir/slurmd.pid"
  stop_daemon "$dir/slurmctld.pid"
  stop_daemon "$dir/munged.pid"
}

stop() {
  [[ -f $conf ]] || {
    say "not running"
    return 0
  }
  if running; then
    # Jobs first, so no job step outlives its daemons.
    scancel --full --quiet --user="$(id -un)" 2> /dev/null || true
    local tries
    for ((tries = 0; tries < 40; ++tries)); do
      [[ -z $(squeue -h -o %i 2> /dev/null) ]] && break
      sleep 0.5
    done
  fi
  stop_daemons
  say "stopped (logs in $dir/log)"
}

status() {
  if running; then
    say "running: $(sinfo -h -N -o '%N %c CPUs %t') (SLURM_CONF=$conf)"
  else
    say "not running"
    return 1
  fi
}

case ${1:-} in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *)
    echo "usage: $0 start|stop|status|env" >&2
    exit 2
    ;;
esac
