#!/bin/bash
# Opt-in check (not part of `cargo test` or .ci/run): a sweep run as a Slurm job array on a
# single-node Slurm started here gives the same CSV, byte for byte, as the same sweep run on
# one machine.
#
# Needs root (it installs the Debian packages slurm-wlm and munge when they are missing and
# starts munged, slurmctld and slurmd) and a built tankrock. Everything it starts runs from a
# private configuration in a temporary directory (SLURM_CONF), and is stopped again on exit;
# an existing Slurm installation's configuration is not touched.
#
# Usage (from the repository root):
#     cargo build --release
#     sudo tests/slurm/run.sh [path/to/tankrock]     # default: $CARGO_TARGET_DIR or target/
set -euo pipefail

exe=${1:-${CARGO_TARGET_DIR:-target}/release/tankrock}
[ -x "$exe" ] || { echo "$exe: not found; build it (cargo build --release) or pass its path" >&2; exit 2; }
exe=$(readlink -f "$exe")
[ "$(id -u)" = 0 ] || { echo "needs root: it installs and starts Slurm and munge" >&2; exit 2; }
repo=$(cd "$(dirname "$0")/../.." && pwd)

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    echo "installing slurm-wlm and munge (Debian packages)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

work=$(mktemp -d /tmp/tankrock-slurm.XXXXXX)
chmod 755 "$work"
started=()
cleanup() {
    set +e
    if [ -n "${SLURM_CONF:-}" ]; then scancel --name=tankrock-sweep --name=tankrock-merge 2>/dev/null; fi
    for pid in "${started[@]}"; do kill "$pid" 2>/dev/null; done
    for pid in "${started[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    done
    rm -rf "$work"
}
trap cleanup EXIT

# munge: the key the package made; start the daemon unless one runs already.
if ! pgrep -x munged >/dev/null; then
    mkdir -p /run/munge && chown munge:munge /run/munge
    runuser -u munge -- /usr/sbin/munged
    started+=("$(pgrep -x -n munged)")
fi

node=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
mkdir -p "$work/state" "$work/spool" "$work/run"
cat > "$SLURM_CONF" <<EOF
ClusterName=tankrock-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$work/run/slurmctld.pid" ] && break; sleep 0.1; done
started+=("$(cat "$work/run/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$work/run/slurmd.pid" ] && break; sleep 0.1; done
started+=("$(cat "$work/run/slurmd.pid")")
for _ in $(seq 100); do
    state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.2
done
[ "$state" = idle ] || { echo "the Slurm node did not come up (state '$state'):" >&2; tail -5 "$work/slurmd.log" "$work/slurmctld.log" >&2; exit 1; }
echo "single-node Slurm up: $(sinfo -h -o '%P %D node(s) %c CPUs %T')"

# The sweep: 8 cases of the FE protocol (Rapier), as 4 shards of 1 CPU.
cd "$work"
cp -r "$repo/models" "$work/models"
grid=(--grid amplitude=0.8,1,1.5,2 --grid restitution=0,0.5)
"$exe" sweep models/lng-51m.toml "${grid[@]}" --jobs 1 --csv "$work/cluster.csv" --emit-sbatch 4 > "$work/sweep.sbatch"
echo "emitted $work/sweep.sbatch ($(wc -l < "$work/sweep.sbatch") lines); submitting"
job=$(sbatch --parsable --wait "$work/sweep.sbatch") || { echo "the job array failed:" >&2; tail -n 5 "$work"/tankrock-sweep-*.log >&2; exit 1; }
echo "array job $job done: $(ls "$work"/cluster.csv.shard-*.csv | wc -l) shard files"
for _ in $(seq 300); do
    [ -z "$(squeue -h --name=tankrock-merge)" ] && break
    sleep 0.2
done
[ -s "$work/cluster.csv" ] || { echo "the merge job wrote no cluster.csv:" >&2; cat "$work"/tankrock-merge-*.log >&2; exit 1; }

"$exe" sweep models/lng-51m.toml "${grid[@]}" --jobs 2 --csv "$work/one-machine.csv"
if cmp "$work/cluster.csv" "$work/one-machine.csv"; then
    echo "PASS: the 4-task job array, merged, equals the one-machine sweep byte for byte ($(($(wc -l < "$work/cluster.csv") - 1)) cases, $(wc -c < "$work/cluster.csv") bytes)"
else
    echo "FAIL: the merged job array differs from the one-machine sweep" >&2
    diff "$work/cluster.csv" "$work/one-machine.csv" >&2 || true
    exit 1
fi
