# A one-node Slurm on this host for the scale-out test: munged and slurmctld/slurmd with every
# socket, key, state, spool and log inside one temp folder and ports of their own, so nothing
# of the machine's own /etc/slurm or /run/munge is read or changed. Source it, then call
# `slurm_cluster_start DIR` (exports SLURM_CONF) and `slurm_cluster_stop` (the caller's EXIT trap).
# Needs root (SlurmUser=root), Debian's slurm-wlm 22.05 and munge; a missing piece is an error.

slurm_cluster_fail() { echo "slurm cluster: $*" >&2; return 1; }

slurm_cluster_start() {
  SLURM_DIR=$1
  for tool in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do
    command -v "$tool" >/dev/null || { slurm_cluster_fail "'$tool' is not installed (slurm-wlm, munge: tools/bootstrap.sh)"; return 1; }
  done
  [ "$(id -u)" = 0 ] || { slurm_cluster_fail "must run as root (SlurmUser=root, munged's key)"; return 1; }
  mkdir -p "$SLURM_DIR"/{munge,state,spool,log}
  chmod 0700 "$SLURM_DIR/munge"
  mungekey --create --keyfile="$SLURM_DIR/munge/munge.key" --force >/dev/null 2>&1 ||
    dd if=/dev/urandom of="$SLURM_DIR/munge/munge.key" bs=1024 count=1 status=none
  chmod 0400 "$SLURM_DIR/munge/munge.key"
  MUNGE_SOCKET=$SLURM_DIR/munge/munge.socket
  munged --force --socket="$MUNGE_SOCKET" --key-file="$SLURM_DIR/munge/munge.key" \
    --pid-file="$SLURM_DIR/munge/munged.pid" --log-file="$SLURM_DIR/log/munged.log" \
    --seed-file="$SLURM_DIR/munge/munged.seed" ||
    { cat "$SLURM_DIR/log/munged.log" >&2; slurm_cluster_fail "munged did not start"; return 1; }

  local node port
  node=$(hostname -s)
  # Ports of its own: a random pair away from Slurm's 6817/6818, so a second run or a real
  # Slurm on the host does not clash.
  port=$((20000 + RANDOM % 20000))
  export SLURM_CONF=$SLURM_DIR/slurm.conf
  cat >"$SLURM_CONF" <<CONF
ClusterName=fxtruth-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$MUNGE_SOCKET
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_DIR/spool
SlurmctldPidFile=$SLURM_DIR/slurmctld.pid
SlurmdPidFile=$SLURM_DIR/slurmd.pid
SlurmctldLogFile=$SLURM_DIR/log/slurmctld.log
SlurmdLogFile=$SLURM_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SlurmdParameters=config_overrides
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=fxtruth Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$SLURM_CONF" || { cat "$SLURM_DIR/log/slurmctld.log" >&2; slurm_cluster_fail "slurmctld did not start"; return 1; }
  slurmd -f "$SLURM_CONF" || { cat "$SLURM_DIR/log/slurmd.log" >&2; slurm_cluster_fail "slurmd did not start"; return 1; }
  local i
  for i in $(seq 1 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qx idle; then return 0; fi
    sleep 0.5
  done
  sinfo >&2
  tail -20 "$SLURM_DIR/log/slurmctld.log" "$SLURM_DIR/log/slurmd.log" >&2
  slurm_cluster_fail "the node did not come up idle in 30 s"
}

# Stops what slurm_cluster_start started, by the pids it recorded (never by name).
slurm_cluster_stop() {
  [ -n "${SLURM_DIR:-}" ] || return 0
  local f pid
  for f in "$SLURM_DIR/slurmd.pid" "$SLURM_DIR/slurmctld.pid" "$SLURM_DIR/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
