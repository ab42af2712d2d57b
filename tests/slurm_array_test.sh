#!/usr/bin/env bash
# The Slurm job array without a cluster (ctest slurm_array_logic): each task of
# scripts/slurm/voxcap-array.sbatch run with SLURM_ARRAY_TASK_ID set, then the summary step,
# must give what `voxcap batch` gives on the same manifest; submit.sh, against a stand-in sbatch
# that records its arguments, must queue one task per take and the summary after them.
# Usage: slurm_array_test.sh VOXCAP_BINARY SOURCE_DIR
set -euo pipefail
voxcap="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$work"

"$voxcap" synth --motion builtin:walk --rig tri3 --frames 40 --quiet --out walk >/dev/null
"$voxcap" synth --motion builtin:jog --rig tri3 --frames 40 --quiet --out jog >/dev/null
mkdir broken && echo "cameras: [{{" >broken/rig.yaml
cat >m.yaml <<YAML
pipeline: $src/pipelines/track.yaml
takes: [walk, broken, jog]
YAML

# The reference: the same manifest through voxcap batch on this machine.
"$voxcap" batch m.yaml --out local --quiet >/dev/null || [ $? -eq 3 ] || fail "voxcap batch failed"

# Without SLURM_ARRAY_TASK_ID the task script says how to submit it.
if msg="$(VOXCAP="$voxcap" bash "$src/scripts/slurm/voxcap-array.sbatch" m.yaml array 2>&1)"; then
  fail "the array script ran outside an array"
fi
grep -q "sbatch --array" <<<"$msg" || fail "no hint on how to submit: $msg"

# Each array task, then the summary step, as Slurm would run them.
n="$("$voxcap" batch m.yaml --list | wc -l)"
[ "$n" -eq 3 ] || fail "--list gives $n takes, not 3"
for i in $(seq 0 $((n - 1))); do
  rc=0
  SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_JOB_ID=7 VOXCAP="$voxcap" \
    bash "$src/scripts/slurm/voxcap-array.sbatch" m.yaml array >"task-$i.log" 2>&1 || rc=$?
  expected=0; [ "$i" -eq 1 ] && expected=3   # take 1 is the broken one
  [ "$rc" -eq "$expected" ] || { cat "task-$i.log"; fail "task $i exited $rc, not $expected"; }
done
[ ! -e array/batch.csv ] || fail "a single task wrote the summary"
VOXCAP="$voxcap" bash "$src/scripts/slurm/voxcap-summary.sbatch" m.yaml array >summary.log 2>&1 ||
  { cat summary.log; fail "the summary step failed"; }
grep -q "3 takes: 2 ok, 1 failed" summary.log || { cat summary.log; fail "summary: $(head -1 summary.log)"; }
# The same states, frames and errors as the local batch (times and fps differ).
cols() { cut -d, -f1-5,10- "$1" | sed "s#$work/##g"; }
diff <(cols local/batch.csv) <(cols array/batch.csv) || fail "batch.csv differs from voxcap batch's"
for take in walk jog; do
  cmp -s "local/takes/$take/joints.csv" "array/takes/$take/joints.csv" ||
    fail "$take/joints.csv differs from voxcap batch's"
done
grep -q "not valid YAML" array/takes/broken/take.json || fail "the broken take's error is not recorded"

# A requeued task (Slurm's --requeue, or a preempted node) finds its take done and skips it.
before="$(cat array/takes/walk/take.json)"
SLURM_ARRAY_TASK_ID=0 VOXCAP="$voxcap" bash "$src/scripts/slurm/voxcap-array.sbatch" m.yaml array >/dev/null 2>&1
[ "$before" = "$(cat array/takes/walk/take.json)" ] || fail "a requeued finished task ran again"

# submit.sh against a stand-in sbatch: one array task per take, the summary after all of them.
mkdir bin
cat >bin/sbatch <<'SH'
#!/usr/bin/env bash
echo "$*" >>"$SBATCH_LOG"
if [[ "$*" == *--array* ]]; then echo 1001; else echo 1002; fi
SH
chmod +x bin/sbatch
SBATCH_LOG="$work/sbatch.log" PATH="$work/bin:$PATH" VOXCAP="$voxcap" \
  bash "$src/scripts/slurm/submit.sh" m.yaml queued --mem=8G >submit.log
grep -q -- "--array=0-2%50 .*--mem=8G .*voxcap-array.sbatch $work/m.yaml $work/queued" sbatch.log ||
  { cat sbatch.log; fail "the array is not submitted with one task per take"; }
grep -q -- "--dependency=afterany:1001 .*voxcap-summary.sbatch $work/m.yaml $work/queued" sbatch.log ||
  { cat sbatch.log; fail "the summary does not wait for the array"; }
grep -q "submitted 3 takes: array job 1001, summary job 1002" submit.log || { cat submit.log; fail "submit.sh output"; }
echo "PASS: 3 array tasks and the summary match voxcap batch; submit.sh queues 0-2 then the summary"
