#!/usr/bin/env bash
# scripts/farm/slurm-submit with hostile job paths and options (issue 17), without Slurm: a fake
# sbatch on PATH records each submission and runs it at once, in submission order (which satisfies
# every afterok dependency), array tasks one after the other. Checked:
#  1. a job in a folder whose name holds a space, quotes, `$(...)`, a tab and a newline: every task
#     runs, the frames are byte-identical to a plain run, the merged report lists every frame, the logs
#     go to <cache>/slurm-logs (no stray folder), and nothing in the name is executed;
#  2. `--frames ""` and a missing value: exit 2 with slurm-submit's own message;
#  3. a method with an anchors stage: its job id is printed (precompute, anchors, array, merge) and
#     the array depends on it.
# Usage: slurm_submit_paths.sh DEFORM SOURCE_DIR
. "$(dirname "$0")/common.sh"
trap 'rm -rf "$FARM_TMP"' EXIT
SUBMIT="$SRC/scripts/farm/slurm-submit"
HAND="$SRC/data/skinning/hand"
mkdir -p "$FARM_TMP/bin" "$FARM_TMP/sbatch"
cat > "$FARM_TMP/bin/sbatch" <<'FAKE'
#!/usr/bin/env bash
# Fake sbatch: records the submission (args, script), runs it now if FAKE_SBATCH_RUN=1, prints ID;cluster.
set -u
dir="$FAKE_SBATCH_DIR"
id=$(( $(cat "$dir/last" 2>/dev/null || echo 99) + 1 ))
echo "$id" > "$dir/last"
name="" array="" output="" dep="" wait=0
for a in "$@"; do
  printf '%q\n' "$a" >> "$dir/$id.args"
  case "$a" in
    --job-name=*) name="${a#--job-name=}" ;;
    --array=*) array="${a#--array=}" ;;
    --output=*) output="${a#--output=}" ;;
    --dependency=afterok:*) dep="${a#--dependency=afterok:}" ;;
    --wait) wait=1 ;;
  esac
done
cat > "$dir/$id.sh"
status=0
if [ "${FAKE_SBATCH_RUN:-0}" = 1 ]; then
  if [ -n "$dep" ] && [ "$(cat "$dir/$dep.status")" != 0 ]; then
    status=1  # a failed dependency: never runs (--kill-on-invalid-dep)
  elif [ -n "$array" ]; then
    range="${array%%%*}"
    for i in $(seq "${range%-*}" "${range#*-}"); do
      out="${output//%x/$name}"; out="${out//%A/$id}"; out="${out//%a/$i}"
      SLURM_ARRAY_TASK_ID=$i bash "$dir/$id.sh" > "$out" 2>&1 || status=1
    done
  else
    out="${output//%x/$name}"; out="${out//%j/$id}"
    bash "$dir/$id.sh" > "$out" 2>&1 || status=1
  fi
fi
echo "$status" > "$dir/$id.status"
echo "$id;fake"
[ "$wait" = 0 ] || exit "$status"
FAKE
chmod +x "$FARM_TMP/bin/sbatch"
export PATH="$FARM_TMP/bin:$PATH" FAKE_SBATCH_DIR="$FARM_TMP/sbatch"

# hand_job FILE: the hand's 34 frames, outputs, report and cache next to FILE.
hand_job() {
  cat > "$1" <<JOB
{ "kind": "skeletal", "rest": "$HAND/rest.obj", "skeleton": "$HAND/skeleton.tgf",
  "handles": "$HAND/handles.dmat", "poses": { "dmat": "$HAND/pose.dmat" }, "cache": "cache",
  "output": { "mesh": "out/hand.####.obj", "report": "out/report.json" } }
JOB
}
cd "$FARM_TMP"
mkdir ref && hand_job ref/job.json
"$DEFORM" -q run ref/job.json || fail "the plain run failed"

echo "== 1. a job folder with a space, quotes, \$(...), a tab and a newline"
shot="$FARM_TMP/shot a'b \"c\" \$(touch PWNED) \`touch PWNED\` ;x"$'\t'"tab"$'\n'"nl"
mkdir -p "$shot" && hand_job "$shot/job.json"
ids="$(FAKE_SBATCH_RUN=1 bash "$SUBMIT" "$shot/job.json" --chunk 10 --deform "$DEFORM" --wait)" ||
  { cat "$shot"/cache/slurm-logs/* 2>/dev/null | tail -20; fail "slurm-submit failed on the hostile path"; }
[ "$(echo "$ids" | wc -l)" -eq 3 ] || fail "expected 3 job ids (precompute, array, merge): $ids"
for f in $(seq 1 34); do
  name="$(printf 'hand.%04d.obj' "$f")"
  cmp -s "ref/out/$name" "$shot/out/$name" || fail "$name differs from the plain run's (or is missing)"
done
python3 - "$shot/out/report.json" <<'PY' || fail "merged report"
import json, sys
r = json.load(open(sys.argv[1]))
assert [e["frame"] for e in r["frames"]] == list(range(1, 35)), r["summary"]
assert len(r["merged_from"]) == 4 and r["summary"]["written"] == 34, r["summary"]
PY
[ "$(ls "$shot/cache/slurm-logs" | grep -c -- '-solve-')" -eq 4 ] || fail "the 4 array tasks' logs are not in <cache>/slurm-logs"
# Nothing but the expected entries beside the job folder: no stray log folder of a cut path.
others="$(find "$FARM_TMP" -mindepth 1 -maxdepth 1 ! -name bin ! -name sbatch ! -name ref ! -path "$shot")"
[ -z "$others" ] || fail "stray entries: $others"
[ -z "$(find "$FARM_TMP" -name PWNED)" ] && [ ! -e PWNED ] || fail "a command in the path was executed"
grep -q -- '--job-name=deform-job-precompute' sbatch/100.args || fail "job name: $(cat sbatch/100.args)"

echo "== 2. empty and missing option values"
for args in "--frames ''" "--chunk ''" "--cache ''" "--frames"; do
  set +e
  out="$(eval "bash \"\$SUBMIT\" ref/job.json --deform \"\$DEFORM\" $args" 2>&1)"
  rc=$?
  set -e
  [ $rc -eq 2 ] || fail "$args: exit $rc, expected 2 ($out)"
  case "$out" in "slurm-submit: --"*" needs a value"*) ;; *) fail "$args: unclear message: $out" ;; esac
done

echo "== 3. the anchors job's id"
HUMAN="$SRC/data/skinning/context-aware"
mkdir ctx && cat > ctx/job.json <<JOB
{ "kind": "skeletal", "rest": "$HUMAN/rest.obj", "skeleton": "$HUMAN/skeleton.tgf", "handles": "$HUMAN/handles.dmat",
  "poses": { "dmat": "$HUMAN/pose.dmat" }, "method": "context",
  "examples": [ { "mesh": "$HUMAN/eg0.obj", "pose": "$HUMAN/eg0.dmat" } ],
  "output": { "mesh": "out/f.####.obj", "report": "out/report.json" } }
JOB
ids="$(bash "$SUBMIT" ctx/job.json --chunk 100 --deform "$DEFORM")" || fail "slurm-submit of the context job failed"
[ "$(echo "$ids" | wc -l)" -eq 4 ] || fail "expected 4 job ids (precompute, anchors, array, merge): $ids"
pre="$(echo "$ids" | sed -n 1p)" anchors="$(echo "$ids" | sed -n 2p)" array="$(echo "$ids" | sed -n 3p)"
grep -q -- '--job-name=deform-job-anchors' "sbatch/$anchors.args" || fail "job $anchors is not the anchors job"
grep -q -- "--dependency=afterok:$pre" "sbatch/$anchors.args" || fail "the anchors job does not depend on the precompute"
grep -q -- "--dependency=afterok:$anchors" "sbatch/$array.args" || fail "the array does not depend on the anchors job"
grep -q -- ' anchors ' "sbatch/$anchors.sh" || fail "the anchors job does not run deform anchors"
echo "PASS"
