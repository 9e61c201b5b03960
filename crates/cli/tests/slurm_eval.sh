#!/usr/bin/env bash
# A real single-node Slurm runs `rae eval --quick` as a 4-task job array;
# the shares are merged and an unsharded run is made beside them.
#
# Usage: slurm_eval.sh RAE WORKDIR
#   RAE      the `rae` binary
#   WORKDIR  an empty folder; on success it holds merged.json (from
#            `rae eval merge`) and unsharded.json (`rae eval --quick --json`)
#
# Debian only, as root: installs `slurm-wlm` and `munge` with apt-get if
# missing. Every configuration, key, socket, state, spool, log and pid file
# lives in WORKDIR (slurm.conf found through SLURM_CONF, munge's paths on
# its command line): nothing is written under /etc. The daemons it starts
# are stopped by a trap, by their own pids. Any failure, Slurm not starting
# included, exits non-zero: this never skips.
#
# Array task i (SLURM_ARRAY_TASK_ID, 0-based) runs shard i+1 of 4 (shards
# count from 1).
set -euo pipefail

RAE=$(realpath "$1")
W=$(realpath "$2")
say() { echo "slurm_eval [${SECONDS}s]: $*" >&2; }
die() {
    say "FAILED: $*"
    for f in "$W"/munge/*.log "$W"/log/*.log "$W"/out/*.out; do
        [ -f "$f" ] && { echo "--- $f" >&2; tail -n 30 "$f" >&2; }
    done
    exit 1
}

[ "$(id -u)" = 0 ] || die "needs root (apt-get, daemons)"

# 1. The packages (a few seconds when already there).
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null \
    || ! command -v sbatch >/dev/null; then
    say "installing slurm-wlm and munge"
    export DEBIAN_FRONTEND=noninteractive
    if ! timeout 120 apt-get install -y -q slurm-wlm munge >"$W/apt.log" 2>&1; then
        timeout 60 apt-get update -q >>"$W/apt.log" 2>&1 || true
        timeout 120 apt-get install -y -q slurm-wlm munge >>"$W/apt.log" 2>&1 \
            || { tail -n 20 "$W/apt.log" >&2; die "apt-get install slurm-wlm munge"; }
    fi
fi

# 2. The folders: munged insists on owning its own, unreadable to others.
mkdir -p "$W/munge" "$W/state" "$W/spool" "$W/log" "$W/out" "$W/shares"
chmod 755 "$W"
chown munge:munge "$W/munge"
chmod 700 "$W/munge"

# 3. Daemons, stopped on any exit.
PIDS=()
JOB=
stop() {
    # The tasks first: they are no children of ours, slurmd started them.
    [ -n "$JOB" ] && timeout 5 scancel "$JOB" 2>/dev/null || true
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${PIDS[@]}"; do
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$p" 2>/dev/null || true
    done
}
trap stop EXIT
# A TERM (the test's timeout) ends the script normally, so the trap runs.
trap 'exit 143' TERM INT

KEY="$W/munge/munge.key"
SOCKET="$W/munge/munge.socket"
setpriv --reuid=munge --regid=munge --init-groups mungekey --create --keyfile="$KEY" \
    || die "mungekey"
setpriv --reuid=munge --regid=munge --init-groups munged --foreground --force \
    --key-file="$KEY" --socket="$SOCKET" --pid-file="$W/munge/munged.pid" \
    --log-file="$W/munge/munged.log" --seed-file="$W/munge/munged.seed" \
    >"$W/log/munged.stdout" 2>&1 &
PIDS+=($!)
for _ in $(seq 50); do [ -S "$SOCKET" ] && break; sleep 0.1; done
[ -S "$SOCKET" ] || { cat "$W/munge/munged.log" >&2 || true; die "munged did not start"; }

HOST=$(hostname -s)
CPUS=$(nproc)
MEM=$(( $(free -m | awk '/^Mem:/ {print $2}') * 9 / 10 ))
# Ports of their own, so that another Slurm on the machine does not answer.
CTLD_PORT=$(( 20000 + $$ % 20000 ))
SLURMD_PORT=$(( CTLD_PORT + 1 ))
: >"$W/plugstack.conf"
export SLURM_CONF="$W/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=raeeval
SlurmctldHost=$HOST
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
PlugStackConfig=$W/plugstack.conf
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/log/slurmctld.pid
SlurmdPidFile=$W/log/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=eval Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -i >"$W/log/slurmctld.stdout" 2>&1 &
PIDS+=($!)
slurmd -D >"$W/log/slurmd.stdout" 2>&1 &
PIDS+=($!)
idle=
for _ in $(seq 150); do
    state=$(timeout 5 sinfo -h -N -o '%T' 2>/dev/null | head -n 1 || true)
    case "$state" in idle*|mixed*) idle=1; break ;; esac
    sleep 0.2
done
[ -n "$idle" ] || die "the node did not come up (sinfo: '${state:-nothing}')"
say "slurm is up on $HOST ($CPUS cpus)"

# 4. The array: task i runs shard i+1 of 4, one core each.
cat >"$W/eval.sbatch" <<EOF
#!/bin/bash
#SBATCH --job-name=rae-eval
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=$W/out/task-%a.out
set -e
exec "$RAE" eval --quick --jobs 1 --shard \$((SLURM_ARRAY_TASK_ID + 1))/4 --out "$W/shares"
EOF
# Not `sbatch --wait`: it polls at 2, 10 and 42 s, a 25 s wait for a
# 15 s array. The finished tasks stay in `scontrol` (MinJobAge, 300 s):
# accounting is off.
JOB=$(timeout 10 sbatch --parsable --chdir="$W" "$W/eval.sbatch" 2>"$W/sbatch.err") \
    || { cat "$W/sbatch.err" >&2; die "sbatch"; }
JOB=${JOB%%;*}
say "submitted array job $JOB"
end=$((SECONDS + 150))
while :; do
    info=$(timeout 5 scontrol -o show job "$JOB" 2>/dev/null || true)
    if [ -n "$info" ] && ! grep -qE \
        'JobState=(PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED|RESIZING|SUSPENDED)' \
        <<<"$info"; then
        break
    fi
    [ "$SECONDS" -lt "$end" ] || die "the job array did not finish in time"
    sleep 0.5
done
ok=$(grep 'JobState=COMPLETED' <<<"$info" | grep -c 'ExitCode=0:0' || true)
[ "$ok" = 4 ] || {
    grep -oE 'ArrayTaskId=[0-9]+|JobState=[A-Z_]+|ExitCode=[0-9:]+' <<<"$info" >&2
    die "$ok of 4 array tasks succeeded"
}
say "array done: $(ls "$W/shares" | tr '\n' ' ')"

# 5. The merge, and the same evaluation unsharded.
"$RAE" eval merge "$W/shares" --json >"$W/merged.json" || die "rae eval merge"
"$RAE" eval --quick --json >"$W/unsharded.json" || die "rae eval --quick"
say "ok"
