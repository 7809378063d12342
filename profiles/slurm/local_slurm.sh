#!/usr/bin/env bash
# Prove the SLURM profile on a real SLURM: install slurm-wlm + munge from Debian, start munged,
# slurmctld and slurmd on localhost (2 CPUs), run TARGETS through profiles/slurm, compare every
# result.json angle with the local run in results/ (same config + seed => same numbers), stop the
# daemons by PID. Needs root. Usage:
#   profiles/slurm/local_slurm.sh [CONFIG] [TARGET...]
# default: config/tiny.yaml and the whole study.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
CONFIG=${1:-config/tiny.yaml}; shift || true
TARGETS=("$@")
WORK=${SLURM_WORK:-/tmp/demcal-slurm}
VENV=${SLURM_VENV:-$ROOT/.venv-slurm}
T0=$(date +%s)

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge
fi
if [ ! -x "$VENV/bin/snakemake" ]; then
  python3 -m venv "$VENV" && "$VENV/bin/pip" install -q -e "$ROOT[slurm]"
fi

mkdir -p "$WORK"/{spool,state,log,run}
# SlurmUser=root: the daemons run as root and own their folders
# munge: a key and the daemon, as user munge
if [ ! -s /etc/munge/munge.key ]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
fi
mkdir -p /run/munge && chown munge:munge /run/munge
runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/demcal-munged.pid --force
for _ in $(seq 50); do [ -S /run/munge/munge.socket.2 ] && break; sleep 0.2; done
MUNGE_PID=$(cat /run/munge/demcal-munged.pid)

CONF="$WORK/slurm.conf"
cat > "$CONF" <<CONF
ClusterName=demcal
SlurmctldHost=localhost
SlurmUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/run/slurmctld.pid
SlurmdPidFile=$WORK/run/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
MinJobAge=300
NodeName=localhost NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=2 RealMemory=8000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
# srun inside a job reads the default /etc/slurm/slurm.conf (SLURM_CONF does not reach it)
if [ -e /etc/slurm/slurm.conf ] && ! grep -q "^ClusterName=demcal" /etc/slurm/slurm.conf; then
  echo "/etc/slurm/slurm.conf exists and is not ours: not touching it" >&2; exit 2
fi
mkdir -p /etc/slurm && cp "$CONF" /etc/slurm/slurm.conf
export SLURM_CONF=/etc/slurm/slurm.conf
slurmctld -f "$CONF"
slurmd -f "$CONF"
sleep 3
CTLD_PID=$(cat "$WORK/run/slurmctld.pid"); SLURMD_PID=$(cat "$WORK/run/slurmd.pid")
# a zombie counts as gone (in a container nothing may reap daemons); give up after 10 s
wait_gone() {
  for p in "$@"; do
    for _ in $(seq 50); do
      st=$(awk '{print $3}' "/proc/$p/stat" 2>/dev/null || echo X)
      { [ "$st" = X ] || [ "$st" = Z ]; } && break
      sleep 0.2
    done
  done
}
stop() {
  kill "$SLURMD_PID" "$CTLD_PID" 2>/dev/null || true
  wait_gone "$SLURMD_PID" "$CTLD_PID"
  kill "$MUNGE_PID" 2>/dev/null || true
  wait_gone "$MUNGE_PID"   # it removes its socket on exit: a next run must not race it
  echo "stopped slurmd $SLURMD_PID, slurmctld $CTLD_PID, munged $MUNGE_PID"
}
trap stop EXIT
scontrol update nodename=localhost state=resume 2>/dev/null || true
sinfo

cd "$ROOT"
OUT="$WORK/study"
mkdir -p "$OUT"
# this folder belongs to this script: a lock left by a killed earlier try is stale
"$VENV/bin/snakemake" -s "$ROOT/Snakefile" --directory "$OUT" --configfile "$ROOT/$CONFIG" --unlock -q
"$VENV/bin/snakemake" -s "$ROOT/Snakefile" --directory "$OUT" --configfile "$ROOT/$CONFIG" \
  --workflow-profile "$ROOT/profiles/slurm" "${TARGETS[@]}"
echo "SLURM run finished in $(( $(date +%s) - T0 )) s"

# same numbers as the local run (results/ of this checkout): every simulated result.json, all
# fields but wall times and host-dependent timings
"$VENV/bin/python" - "$OUT" "$ROOT" <<'PY'
import json, sys
from pathlib import Path
out, root = Path(sys.argv[1]), Path(sys.argv[2])
def strip(d):
    if isinstance(d, dict):
        return {k: strip(v) for k, v in d.items() if "wall_time" not in k}
    return d
n, missing = 0, []
for f in sorted((out / "results").glob("**/runs/*/result.json")):
    local = root / f.relative_to(out)
    if not local.exists():
        missing.append(str(f.relative_to(out))); continue
    a, b = strip(json.loads(f.read_text())), strip(json.loads(local.read_text()))
    assert a == b, f"{f.relative_to(out)} differs from the local run"
    n += 1
for f in ("results/verify/summary.json", "results/optimum/optimum.json"):
    if (out / f).exists() and (root / f).exists():
        assert json.loads((out / f).read_text()) == json.loads((root / f).read_text()), f
        print(f"{f}: identical")
assert not missing, f"no local result to compare for {missing}: run the same config locally first"
assert n > 0, "nothing compared"
print(f"{n} run(s) identical to the local run (all fields but wall times)")
PY
echo "local_slurm.sh: total $(( $(date +%s) - T0 )) s"
