# Sourced by the farm tests: a single-node Slurm cluster on localhost, as root, without systemd
# (docs/DESIGN.md section 4's recipe), everything under $FARM_TMP: munged on its own socket and key,
# slurmctld and slurmd on free ports. start_cluster returns 77 (ctest's skip code) with a message
# when the daemons cannot start here; stop_cluster stops them by their pid files.

skip() { echo "SKIP: $*"; exit 77; }

start_cluster() {
  [ "$(id -u)" -eq 0 ] || skip "the Slurm daemons need root (run as root, e.g. in CI's container)"
  local c
  for c in munged slurmctld slurmd sbatch sinfo squeue; do
    command -v "$c" >/dev/null || skip "$c not found: scripts/install_deps.sh installs slurm-wlm and munge"
  done
  local t="$FARM_TMP/slurm"
  mkdir -p "$t/state" "$t/spool" "$t/log" "$t/munge"
  chmod 700 "$t/munge"
  head -c 1024 /dev/urandom > "$t/munge/munge.key"
  chmod 400 "$t/munge/munge.key"
  munged --force --key-file="$t/munge/munge.key" --socket="$t/munge/munge.sock" \
    --pid-file="$t/munge/munged.pid" --log-file="$t/munge/munged.log" --seed-file="$t/munge/munged.seed" \
    >"$t/log/munged.out" 2>&1 || { cat "$t/log/munged.out" "$t/munge/munged.log" 2>/dev/null; skip "munged does not start here"; }
  local port=$(( 20000 + ($$ % 20000) ))
  local host; host="$(hostname -s)"
  cat > "$t/slurm.conf" <<CONF
ClusterName=deformtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$t/munge/munge.sock
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/log/slurmctld.log
SlurmdLogFile=$t/log/slurmd.log
SchedulerType=sched/backfill
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=deformtest Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  export SLURM_CONF="$t/slurm.conf"
  slurmctld -f "$SLURM_CONF" -c >"$t/log/slurmctld.out" 2>&1 || { cat "$t/log/"*; skip "slurmctld does not start here"; }
  slurmd -f "$SLURM_CONF" >"$t/log/slurmd.out" 2>&1 || { cat "$t/log/"*; skip "slurmd does not start here"; }
  local i state=""
  for i in $(seq 1 60); do
    state="$(sinfo -h -o %T 2>/dev/null | head -1 || true)"
    case "$state" in idle*|mix*|alloc*) return 0 ;; esac
    sleep 0.5
  done
  tail -n 20 "$t/log/slurmctld.log" "$t/log/slurmd.log" 2>/dev/null
  skip "the Slurm node did not come up (state '$state')"
}

stop_cluster() {
  local t="$FARM_TMP/slurm" f
  for f in "$t/slurmd.pid" "$t/slurmctld.pid" "$t/munge/munged.pid"; do
    [ -f "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 0.5
}
