#!/usr/bin/env bash
# End-to-end test of `mcrt slurm` on a real one-node Slurm cluster (scripts/slurm-cluster.sh),
# run by .ci/run after the test suite. Needs root (it installs slurm-wlm and munge when they
# are missing and starts the daemons); stops the cluster and removes its files at the end,
# whatever happens, so that it can run again.
#
#   1. 4 parts of cornell through Slurm: the merged EXR is the file a local render of the same
#      samples writes, byte for byte;
#   2. a part requeued while it runs (scontrol requeue) resumes from its checkpoint, and the
#      merged EXR is still that file;
#   3. a part whose scene file was made unreadable fails; `mcrt slurm status` names the part
#      and the error, the merge job stays waiting, and `mcrt merge` names the missing part.
#
# Prints `slurm-e2e: N passed, 0 failed` at the end, or stops at the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)

log() { echo "slurm-e2e: $*" >&2; }
fail() {
    log "FAILED: $*"
    exit 1
}

cargo build --release -q -p mcrt-cli
MCRT=$REPO/target/release/mcrt
[ -x "$MCRT" ] || fail "no $MCRT"

WORK=$(mktemp -d /var/tmp/mcrt-slurm-e2e.XXXXXX)
export MCRT_SLURM_ROOT=$WORK/cluster
cleanup() {
    scripts/slurm-cluster.sh stop >/dev/null 2>&1 || true
    rm -rf "$WORK"
}
trap cleanup EXIT
# (not inside eval, so that a failed start stops the test)
ENV_LINE=$(scripts/slurm-cluster.sh start)
eval "$ENV_LINE"
[ -n "${SLURM_CONF:-}" ] || fail "the cluster did not start"
export SLURM_CONF

# waits until FILE exists (or SECONDS pass: then fails)
wait_for() {
    local file=$1 seconds=$2 what=$3
    for _ in $(seq $((seconds * 10))); do
        [ -e "$file" ] && return 0
        if grep -qs '^failed' "$(dirname "$file")"/part-*.state; then
            break
        fi
        sleep 0.1
    done
    squeue >&2 || true
    "$MCRT" slurm status "$(dirname "$file")" >&2 || true
    cat "$(dirname "$file")"/logs/* >&2 || true
    grep -v 'debug' "$MCRT_SLURM_ROOT/log/slurmctld.log" | tail -n 40 >&2 || true
    fail "$what: $file did not appear within $seconds s (or a part failed)"
}

passed=0

# --- 1. four parts, merged, equal to one local render ---------------------------------------
J1=$WORK/j1
"$MCRT" render cornell --size 64x64 --spp 40 --threads 2 -o "$WORK/local1.exr" -q
"$MCRT" slurm submit cornell --size 64x64 --spp 40 --parts 4 --dir "$J1" -o "$WORK/merged1.exr"
wait_for "$J1/merge.state" 300 "the merge of 4 parts"
grep -q '^done' "$J1/merge.state" || fail "merge: $(cat "$J1/merge.state")"
cmp "$WORK/merged1.exr" "$WORK/local1.exr" || fail "4 parts merged through Slurm differ from the local render"
"$MCRT" slurm status "$J1" | tee "$WORK/status1.txt"
[ "$(grep -c '  done' "$WORK/status1.txt")" -eq 4 ] || fail "status does not show 4 parts done"
log "4 parts through Slurm: the merged EXR is the local render's file, byte for byte"
passed=$((passed + 1))

# --- 2. a part requeued while it runs ---------------------------------------------------------
J2=$WORK/j2
ARGS=(cornell --size 128x128 --spp 600)
"$MCRT" render "${ARGS[@]}" --threads 2 -o "$WORK/local2.exr" -q
"$MCRT" slurm submit "${ARGS[@]}" --parts 2 --checkpoint-every 0.5 --dir "$J2" -o "$WORK/merged2.exr"
JOB2=$(sed -n 's/^render_job=//p' "$J2/job.txt")
# while the parts run (2 CPUs, 1 each): wait for part 1's first checkpoint, then requeue it
wait_for "$J2/part-1.ckpt" 120 "part 1's first checkpoint"
scontrol requeue "${JOB2}_1"
log "requeued task ${JOB2}_1 while it ran"
# Slurm holds a requeued job back for a while before it may start again (a real cluster's
# node gets time to clean up); here it may start at once. Under heavy load Slurm 22.05 has
# been seen to end the requeued task instead of queueing it again, and to mark the merge's
# afterok dependency as never satisfied; then the test does what `mcrt slurm status` tells a
# user to do (submit the task again, merge by hand). Either way part 1 must resume from the
# checkpoint its SIGTERM left, and the merge must equal the local render.
JOB2M=$(sed -n 's/^merge_job=//p' "$J2/job.txt")
in_queue() { squeue -h -r -j "$JOB2" -o '%i' | grep -qx "${JOB2}_1"; }
gone=0 resubmitted=0
for _ in $(seq 1200); do
    grep -qs '^done' "$J2/part-1.state" && break
    if squeue -h -r -j "$JOB2" -o '%i %T %r' | grep -qx "${JOB2}_1 PENDING BeginTime"; then
        scontrol update JobId="${JOB2}_1" StartTime=now || true
    fi
    if [ $resubmitted -eq 0 ] && grep -qs '^stopped' "$J2/part-1.state" && ! in_queue; then
        gone=$((gone + 1))
        if [ $gone -ge 25 ]; then
            log "Slurm ended the requeued task ${JOB2}_1; submitting it again"
            "$MCRT" slurm status "$J2" >&2 || true
            sbatch --array=1 "$J2/render.sbatch" >&2
            resubmitted=1
        fi
    else
        gone=0
    fi
    sleep 0.2
done
grep -qs '^done' "$J2/part-1.state" || {
    "$MCRT" slurm status "$J2" >&2 || true
    fail "part 1 did not finish after the requeue: $(cat "$J2/part-1.state")"
}
if [ $resubmitted -eq 1 ] && squeue -h -j "$JOB2M" -o %r | grep -q DependencyNeverSatisfied; then
    log "the merge job waits for a dependency that cannot be met; merging by hand"
    scancel "$JOB2M"
    bash "$J2/merge.sbatch" >&2 || true
fi
wait_for "$J2/merge.state" 600 "the merge after the requeue"
grep -q '^done' "$J2/merge.state" || fail "merge after requeue: $(cat "$J2/merge.state")"
grep -q 'SIGTERM' "$J2/logs/part-1.log" || fail "part 1 was not stopped by SIGTERM: $(cat "$J2/logs/part-1.log")"
grep -q 'resumed at' "$J2/logs/part-1.log" || fail "part 1 did not resume from its checkpoint: $(cat "$J2/logs/part-1.log")"
cmp "$WORK/merged2.exr" "$WORK/local2.exr" || fail "the merge with a requeued part differs from the local render"
"$MCRT" slurm status "$J2"
log "a part requeued while it ran resumed from its checkpoint; the merged EXR is still the local render's file"
passed=$((passed + 1))

# --- 3. a part whose scene file is unreadable -------------------------------------------------
J3=$WORK/j3
SCENE=$WORK/box.toml
cp scenes/cornell.toml "$SCENE"
"$MCRT" slurm submit "$SCENE" --size 32x32 --spp 8 --parts 2 --dir "$J3" -o "$WORK/merged3.exr" --sbatch-arg=--hold
JOB3=$(sed -n 's/^render_job=//p' "$J3/job.txt")
JOB3M=$(sed -n 's/^merge_job=//p' "$J3/job.txt")
# --hold went to both jobs: the merge may go on waiting for its dependency
scontrol release "$JOB3M"
scontrol release "${JOB3}_0"
wait_for "$J3/part-0.exr" 60 "part 0"
wait_for "$J3/part-0.state" 60 "part 0's state"
for _ in $(seq 100); do grep -q '^done' "$J3/part-0.state" && break; sleep 0.1; done
# root reads a file whatever its mode (and the jobs run as root here), so a folder takes the
# scene's place: no one can read it as a file
rm "$SCENE"
mkdir "$SCENE"
scontrol release "${JOB3}_1"
for _ in $(seq 600); do grep -qs '^failed' "$J3/part-1.state" && break; sleep 0.1; done
grep -qs '^failed' "$J3/part-1.state" || fail "part 1 did not fail: $(cat "$J3/part-1.state" 2>&1)"
sleep 2
"$MCRT" slurm status "$J3" | tee "$WORK/status3.txt"
grep -q "part 1/2 .*failed: exit 2: error: $SCENE: Is a directory" "$WORK/status3.txt" || fail "status does not say why part 1 failed"
grep -q "merge: .*waits for ever: part 1/2 failed" "$WORK/status3.txt" || fail "status does not say the merge waits for part 1"
squeue -h -j "$JOB3M" -o %r | grep -q DependencyNeverSatisfied || fail "the merge job is not waiting: $(squeue -h -j "$JOB3M" -o '%T %r')"
if bash "$J3/merge.sbatch" 2>"$WORK/merge3.err"; then fail "the merge of one part of two succeeded"; fi
cat "$WORK/merge3.err"
grep -q "missing part 1/2 (samples 4..8)" "$WORK/merge3.err" || fail "merge does not name the missing part"
log "an unreadable scene file fails its part; status and merge say which and why"
passed=$((passed + 1))

echo "slurm-e2e: $passed passed, 0 failed"
