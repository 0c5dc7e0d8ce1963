#!/usr/bin/env bash
# `koebe batch` on a real SLURM: installs Debian's slurmctld, slurmd and munge if missing, starts a
# one-node cluster on this machine, runs a manifest over the bundled meshes as a job array of three
# shards (`sbatch --wait --array=0-2`, each task `koebe batch --shard I/N`), merges the shards'
# summaries and compares the merged summary and every output with a run of the same manifest on
# this machine without SLURM (timings aside). When the daemons cannot start it says so and fails.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

fail() {
    echo "slurm test FAILED: $*" >&2
    exit 1
}

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    echo "== installing slurmctld, slurmd, munge"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq || fail "apt-get update failed"
    apt-get install -y -qq slurmctld slurmd slurm-client munge >/dev/null || fail "cannot install slurmctld slurmd munge"
fi

cargo build --quiet -p koebe-cli --bin koebe
koebe="$root/target/debug/koebe"

work=$(mktemp -d /tmp/koebe-slurm.XXXXXX)
cleanup() {
    for file in "$work/slurmctld.pid" "$work/slurmd.pid" /run/munge/koebe-test-munged.pid; do
        [ -s "$file" ] && kill "$(cat "$file")" 2>/dev/null || true
    done
    sleep 1
    rm -rf "$work"
}
trap cleanup EXIT

show_logs() {
    for log in "$work"/*.log; do
        [ -f "$log" ] && { echo "--- $log"; tail -n 30 "$log"; } >&2
    done
}

echo "== munge"
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
    if [ ! -s /etc/munge/munge.key ]; then
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
    chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
    chmod 0700 /etc/munge
    chmod 0400 /etc/munge/munge.key
    # The pid file goes where the munge user may write; cleanup stops the daemon through it.
    runuser -u munge -- munged --pid-file=/run/munge/koebe-test-munged.pid || { show_logs; fail "munged did not start"; }
    sleep 1
    munge -n | unmunge >/dev/null || fail "munge does not authenticate (munged: $(tail -n 3 /var/log/munge/munged.log 2>/dev/null))"
fi

echo "== one-node cluster"
# slurmctld serves only as the host it is named for.
node=$(hostname -s)
cpus=$(nproc)
memory=$(awk '/MemTotal/ {print int($2 / 1024) - 1024}' /proc/meminfo)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=koebe
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=batch Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF" || { show_logs; fail "slurmctld did not start"; }
slurmd -f "$SLURM_CONF" -N "$node" || { show_logs; fail "slurmd did not start"; }
state=""
for _ in $(seq 1 30); do
    state=$(timeout 5 sinfo -h -N -o %T 2>/dev/null | head -n 1 || true)
    [ "$state" = idle ] && break
    sleep 1
done
[ "$state" = idle ] || { show_logs; fail "the node did not come up (state '$state')"; }
sinfo

echo "== manifest over the bundled meshes"
manifest="$work/jobs.jsonl"
job() { # command input stem options-json
    printf '{"command": "%s", "input": "%s", "options": %s, "outputs": {"map": "%s.obj", "png": "%s.png", "report": "%s.json"}}\n' \
        "$1" "$root/data/$2" "$4" "$3" "$3" "$3"
}
{
    job disk meshes/gc_cat_head.obj cat_head_bff '{"method": "bff"}'
    job disk meshes/gc_lego.ply lego_lscm '{"method": "lscm"}'
    job disk meshes/bff_hemisphere.obj hemisphere_tutte '{"method": "tutte"}'
    job disk meshes/bff_spothead.obj.gz spothead_bff '{}'
    job disk face/cfwen_face.off cfwen_face_scp '{"method": "scp"}'
    job sphere meshes/potpourri3d_bunny_small.ply bunny_sphere '{}'
    job torus meshes/odedstein_torus.obj torus '{}'
    job torus meshes/gc_bob_small.ply bob_torus '{}'
    job annulus face/head_neck_annulus_generic_neutral_mesh.obj head_neck '{}'
} >"$manifest"
wc -l <"$manifest"

echo "== local run"
"$koebe" batch "$manifest" --jobs 2 --out "$work/local"

echo "== job array"
cat >"$work/shard.sbatch" <<JOB
#!/bin/bash
#SBATCH --job-name=koebe-batch
#SBATCH --array=0-2
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=$work/task-%a.out
"$koebe" batch "$manifest" --jobs 1 --out "$work/cluster" --shard "\$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT"
JOB
if ! sbatch --wait --chdir="$work" "$work/shard.sbatch"; then
    cat "$work"/task-*.out >&2 || true
    show_logs
    fail "the job array did not succeed"
fi
cat "$work"/task-*.out
for index in 0 1 2; do
    [ -s "$work/cluster/shards/$index-of-3/summary.json" ] || fail "shard $index/3 wrote no summary"
done

echo "== merge and compare"
"$koebe" batch merge "$work/cluster"
python3 - "$work/local" "$work/cluster" <<'PY'
import json, pathlib, sys

local, cluster = map(pathlib.Path, sys.argv[1:3])

def untimed(value):
    """The value with every "seconds" field (the job's and the report's timings) removed."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if "seconds" not in k}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value

def summary(folder):
    text = (folder / "summary.json").read_text().replace(str(folder), "OUT")
    return untimed(json.loads(text))

a, b = summary(local), summary(cluster)
jobs = len(a["jobs"])
assert a["ok"] == jobs and a["failed"] == 0, f"local run: {a['ok']} of {jobs} ok"
assert a == b, "the merged summary differs from the local run's"
for job in json.loads((local / "summary.json").read_text())["jobs"]:
    for name, path in job["outputs"].items():
        mine = pathlib.Path(path)
        theirs = cluster / mine.relative_to(local)
        if name == "report":
            same = untimed(json.loads(mine.read_text())) == untimed(json.loads(theirs.read_text()))
        else:
            same = mine.read_bytes() == theirs.read_bytes()
        assert same, f"{theirs} differs from {mine}"
print(f"merged summary of 3 shards equals the local run: {jobs} jobs, every output the same")
PY
echo "slurm test passed"
