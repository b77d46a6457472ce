#!/usr/bin/env bash
# Runs a sharded `hquad batch` on a real single-node Slurm started here:
# installs Debian's slurm-wlm and munge if missing, writes a munge key and a
# slurm.conf for this machine (its CPUs and memory) into a temporary folder,
# starts munged, slurmctld and slurmd on localhost, submits
# scripts/slurm/submit.sh with K = 4 over the shared meshes, waits (bounded),
# and checks the merged results and every output byte for byte against a
# local `hquad batch` of the same jobs. Everything it started is stopped on
# exit, success or not.
#
#   tests/slurm/run_slurm_test.sh [path/to/hquad]   (default build/hquad)
#
# Environment: HQUAD_SLURM_MESHES (default ../shared/data/meshes of the
# checkout, else /work/shared/data/meshes), HQUAD_SLURM_TARGET (default 800
# output vertices, to keep it near a minute), HQUAD_SLURM_WAIT (seconds,
# default 600).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
hquad=$(realpath "${1:-$root/build/hquad}")
[ -x "$hquad" ] || { echo "slurm test: no hquad program at $hquad (build first)" >&2; exit 1; }
meshes=${HQUAD_SLURM_MESHES:-$root/../shared/data/meshes}
[ -d "$meshes" ] || meshes=/work/shared/data/meshes
[ -d "$meshes" ] || { echo "slurm test: no mesh folder (set HQUAD_SLURM_MESHES)" >&2; exit 1; }
target=${HQUAD_SLURM_TARGET:-800}
wait_max=${HQUAD_SLURM_WAIT:-600}
K=4

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm test: installing slurm-wlm and munge" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

tmp=$(mktemp -d /tmp/hquad-slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  local rc=$?
  if [ -n "${SLURM_CONF:-}" ]; then scancel --full --user="$(id -un)" >/dev/null 2>&1 || true; fi
  for f in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null || true
  done
  sleep 1
  for f in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null || true
  done
  if [ $rc -ne 0 ]; then
    echo "slurm test: FAILED (logs below)" >&2
    # stdout to the log first, then errors (an unmatched glob) away: the
    # other order sent the logs themselves to /dev/null.
    tail -n 20 "$tmp"/*.log "$tmp"/out/slurm-*.log >&2 2>/dev/null || true
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT INT TERM

# munge: its own key, socket and files in $tmp (a system munged, if any, is
# left alone).
mkdir -p "$tmp"/munge
chmod 700 "$tmp"/munge
dd if=/dev/urandom of="$tmp"/munge/munge.key bs=1024 count=1 status=none
chmod 400 "$tmp"/munge/munge.key
munged --force --key-file="$tmp"/munge/munge.key --socket="$tmp"/munge/munge.sock \
  --pid-file="$tmp"/munged.pid --log-file="$tmp"/munged.log --seed-file="$tmp"/munge/munge.seed

host=$(hostname -s)
cpus=$(nproc)
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
# Two free ports below the kernel's ephemeral range: a random port inside it
# can be held by a client socket of an earlier stage (the browser and server
# tests), and then slurmctld or slurmd cannot bind and the node never comes up.
port=$(/usr/bin/python3 - <<'PY'
import random, socket
lo = int(open("/proc/sys/net/ipv4/ip_local_port_range").read().split()[0])
for _ in range(200):
    p = random.randrange(10000, lo - 2)
    try:
        for q in (p, p + 1):
            s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            s.bind(("", q))
            s.close()
    except OSError:
        continue
    print(p)
    break
else:
    raise SystemExit("slurm test: no two free ports found")
PY
)
mkdir -p "$tmp"/state "$tmp"/spool
cat > "$tmp"/slurm.conf <<CONF
ClusterName=hquadtest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=hquad Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -i -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 1
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || { echo "slurm test: the node did not come up" >&2; exit 1; }

# The array: K tasks of one CPU each (all run at once on this node when it
# has K CPUs, else in turns), then the merge.
out=$tmp/out
start=$(date +%s)
read -r array merge < <(HQUAD="$hquad" SBATCH_ARGS="--cpus-per-task=1 --mem-per-cpu=1G" \
  bash "$root"/scripts/slurm/submit.sh $K "$out" "$meshes" --target-vertices "$target")
echo "slurm test: array $array, merge $merge" >&2
while squeue -h -j "$array,$merge" 2>/dev/null | grep -q .; do
  [ $(( $(date +%s) - start )) -lt "$wait_max" ] || { echo "slurm test: jobs still queued after ${wait_max}s" >&2; exit 1; }
  sleep 2
done
echo "slurm test: array and merge done in $(( $(date +%s) - start )) s" >&2
for i in $(seq 0 $((K - 1))); do
  [ -f "$out/results.shard-$i-of-$K.jsonl" ] || { echo "slurm test: shard $i wrote no results" >&2; exit 1; }
done
[ -s "$out/results.jsonl" ] || { echo "slurm test: the merge job wrote no results.jsonl" >&2; exit 1; }

# The same jobs on this machine, without Slurm.
"$hquad" batch "$meshes" --out "$tmp"/local --target-vertices "$target" -q || [ $? -eq 5 ]
/usr/bin/python3 - "$out" "$tmp"/local <<'PY'
import json, os, sys
slurm, local = sys.argv[1], sys.argv[2]
def load(d):
    rows = [json.loads(l) for l in open(os.path.join(d, "results.jsonl"))]
    # Times differ run to run; paths and the hash (which holds them) differ by folder.
    return [{k: v for k, v in r.items() if k not in ("seconds", "stages", "hash", "input", "output")}
            | {"name": os.path.basename(r["output"])} for r in rows]
a, b = load(slurm), load(local)
assert len(a) == len(b) and len(a) > 0, (len(a), len(b))
for x, y in zip(a, b):
    assert x == y, (x, y)
    if x["status"] == "ok":
        pa, pb = os.path.join(slurm, x["name"]), os.path.join(local, y["name"])
        assert open(pa, "rb").read() == open(pb, "rb").read(), pa
ok = sum(x["status"] == "ok" for x in a)
print(f"slurm test: {len(a)} jobs ({ok} ok), merged results and outputs identical to the local batch",
      file=sys.stderr)
PY
