#!/usr/bin/env bash
# Killed, stopped and racing `deform run` tasks (issue 10, docs/FARM.md), on the human's sequence:
#  1. SIGKILL mid-sequence, rerun with --skip-existing: byte-identical to an uninterrupted run; a stale
#     temporary of a dead process (outputs and cache) is swept;
#  2. the same after truncating one written frame and the cache entry by hand (and a 0-byte frame);
#     a directory at a frame's path is refused up front, naming it;
#  3. SIGTERM and SIGINT: exit 143 / 130 at once, no temporary left;
#  4. two runs started together on one job and one cache: the same files as one run.
# Usage: task_safety.sh DEFORM SOURCE_DIR
. "$(dirname "$0")/common.sh"
trap 'rm -rf "$FARM_TMP"' EXIT
N=60  # frames of the sequence used here (1-N): enough for the kill to land mid-sequence
cd "$FARM_TMP"
write_job ref.json "$FARM_TMP/ref"
write_job job.json "$FARM_TMP/out"
"$DEFORM" -q --cache "$FARM_TMP/cache-ref" run ref.json --frames 1-$N || fail "reference run failed"
[ "$(count_frames ref)" -eq $N ] || fail "reference run wrote $(count_frames ref) frames, not $N"

echo "== 1. SIGKILL mid-sequence, then --skip-existing"
"$DEFORM" -q --threads 1 --cache "$FARM_TMP/cache" run job.json --frames 1-$N &
pid=$!
for _ in $(seq 1 600); do [ "$(count_frames out)" -ge 5 ] && break; sleep 0.02; done
kill -9 $pid
wait $pid 2>/dev/null && fail "the killed run exited 0" || true
killed_at="$(count_frames out)"
echo "killed after $killed_at of $N frames"
[ "$killed_at" -ge 1 ] && [ "$killed_at" -lt $N ] || fail "the kill did not land mid-sequence ($killed_at frames)"
# Temporaries of a dead process, as a kill -9 during a write leaves them.
sh -c 'exit 0' & dead=$!; wait $dead
echo partial > "out/.human.0002.obj.tmp-$dead-0"
echo partial > "cache/.skeletal-fields-0000.deformcache.tmp-$dead-3"
"$DEFORM" --cache "$FARM_TMP/cache" run job.json --frames 1-$N --skip-existing > resume.log 2>&1 || { cat resume.log; fail "resume failed"; }
grep -q "temporary file(s) left by killed runs" resume.log || { cat resume.log; fail "stale temporaries not reported"; }
same_frames ref out 1 $N
no_temporaries out cache
grep -q "skipped" resume.log || fail "resume log has no skip count"

echo "== 2. a frame truncated, a frame emptied, the cache entry truncated, a directory at a frame's path"
truncate -s 1000 out/human.0004.obj
: > out/human.0009.obj
entry="$(ls cache/skeletal-fields-*.deformcache)"
truncate -s $(( $(stat -c %s "$entry") / 2 )) "$entry"
"$DEFORM" --cache "$FARM_TMP/cache" run job.json --frames 1-$N --skip-existing > resume2.log 2>&1 || { cat resume2.log; fail "second resume failed"; }
grep -q "2 frames written, $((N - 2)) skipped" resume2.log || { cat resume2.log; fail "expected 2 frames re-solved"; }
grep -q "corrupt or truncated" resume2.log || { cat resume2.log; fail "the truncated cache entry was not detected"; }
same_frames ref out 1 $N
cmp -s "$entry" "$(ls cache-ref/skeletal-fields-*.deformcache)" || fail "the rebuilt cache entry differs from the reference's"
rm out/human.0011.obj out/human.0012.obj && mkdir out/human.0011.obj
set +e
"$DEFORM" --cache "$FARM_TMP/cache" run job.json --frames 1-$N --skip-existing > dir.log 2>&1
rc=$?
set -e
# Refused before the first frame, naming the path (an output that is not a regular file, issue 17).
[ $rc -eq 2 ] || { cat dir.log; fail "a directory at a frame's path: exit $rc, expected 2 (refused up front)"; }
grep -q "/output/mesh: the output .*human.0011.obj exists and is a folder" dir.log || { cat dir.log; fail "the folder at frame 11's path is not named"; }
[ -d out/human.0011.obj ] && [ ! -e out/human.0012.obj ] || fail "the refused run touched the outputs"
rmdir out/human.0011.obj
"$DEFORM" -q --cache "$FARM_TMP/cache" run job.json --frames 1-$N --skip-existing || fail "resume after the folder failed"
same_frames ref out 11 12
no_temporaries out cache

echo "== 3. SIGTERM and SIGINT stop at once and cleanly"
for sig in TERM INT; do
  rm -rf out-$sig
  write_job sig.json "$FARM_TMP/out-$sig"
  # A fresh cache: the signal may land in the precompute or in the frames.
  "$DEFORM" -q --threads 1 --cache "$FARM_TMP/cache" run sig.json --frames 1-$N &
  pid=$!
  for _ in $(seq 1 600); do [ "$(count_frames out-$sig)" -ge 3 ] && break; sleep 0.02; done
  start=$(date +%s%N)
  kill -$sig $pid
  set +e; wait $pid; rc=$?; set -e
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  want=$([ $sig = TERM ] && echo 143 || echo 130)
  [ $rc -eq "$want" ] || fail "SIG$sig: exit $rc, expected $want"
  [ $ms -lt 2000 ] || fail "SIG$sig: the run took $ms ms to stop"
  no_temporaries out-$sig cache
  echo "SIG$sig: exit $rc after $ms ms, $(count_frames out-$sig) frames kept"
done

echo "== 4. two runs started together on one job and one cache"
write_job race.json "$FARM_TMP/race"
"$DEFORM" -q --cache "$FARM_TMP/cache-race" run race.json --frames 1-30 > race1.log 2>&1 &
p1=$!
"$DEFORM" -q --cache "$FARM_TMP/cache-race" run race.json --frames 1-30 > race2.log 2>&1 &
p2=$!
wait $p1 || { cat race1.log; fail "first racing run failed"; }
wait $p2 || { cat race2.log; fail "second racing run failed"; }
same_frames ref race 1 30
[ "$(count_frames race)" -eq 30 ] || fail "racing runs wrote $(count_frames race) frames"
[ "$(ls cache-race/*.deformcache | wc -l)" -eq "$(ls cache-ref/*.deformcache | wc -l)" ] || fail "racing runs left extra cache entries"
for e in cache-ref/*.deformcache; do
  cmp -s "$e" "cache-race/$(basename "$e")" || fail "cache entry $(basename "$e") differs after the race"
done
no_temporaries race cache-race
echo "PASS"
