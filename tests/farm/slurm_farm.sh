#!/usr/bin/env bash
# The human's 394-frame sequence (configs/human-poisson.json) through scripts/farm/slurm-submit on a
# single-node Slurm cluster started here (munged, slurmctld, slurmd on localhost), in chunks of 25:
# every frame byte-identical to a single-process `deform run`, the merged report listing 394 frames.
# Skips (exit 77) with a message only where the daemons cannot start.
# Usage: slurm_farm.sh DEFORM SOURCE_DIR
. "$(dirname "$0")/common.sh"
. "$(dirname "$0")/slurm_cluster.sh"
trap 'stop_cluster; rm -rf "$FARM_TMP"' EXIT
start_cluster
cd "$FARM_TMP"
write_job ref.json "$FARM_TMP/ref"
write_job farm.json "$FARM_TMP/farm"
# The single-process reference, with a cache of its own: nothing is shared with the farm run.
"$DEFORM" -q --cache "$FARM_TMP/cache-ref" run ref.json || fail "single-process run failed"
[ "$(count_frames ref)" -eq 394 ] || fail "the single-process run wrote $(count_frames ref) frames"

start=$SECONDS
ids="$(bash "$SRC/scripts/farm/slurm-submit" farm.json --chunk 25 --throttle 2 --cache "$FARM_TMP/cache-farm" \
        --deform "$DEFORM" --wait)" || { cat "$FARM_TMP"/cache-farm/slurm-logs/* 2>/dev/null | tail -40; fail "slurm-submit failed"; }
echo "Slurm jobs: $(echo $ids) in $((SECONDS - start)) s"
[ "$(echo "$ids" | wc -l)" -eq 3 ] || fail "expected 3 job ids (precompute, array, merge): $ids"
array="$(echo "$ids" | sed -n 2p)"
tasks="$(ls cache-farm/slurm-logs/ | grep -c -- "-solve-${array}_")"
[ "$tasks" -eq 16 ] || fail "expected 16 array tasks (394 frames in chunks of 25), found $tasks logs"
same_frames ref farm 1 394
[ "$(count_frames farm)" -eq 394 ] || fail "the farm wrote $(count_frames farm) frames"
[ "$(ls farm/report.*-*.json | wc -l)" -eq 16 ] || fail "expected one report per chunk"
python3 - "$FARM_TMP/farm/report.json" <<'PY' || fail "merged report"
import json, sys
r = json.load(open(sys.argv[1]))
frames = [e["frame"] for e in r["frames"]]
assert frames == list(range(1, 395)), f"merged report lists {len(frames)} frames"
assert all("error" not in e and not e.get("skipped") for e in r["frames"]), "a frame failed or was skipped"
assert len(r["merged_from"]) == 16 and r["summary"]["written"] == 394, r["summary"]
print("merged report: 394 frames from 16 chunk reports")
PY
no_temporaries farm cache-farm
echo "PASS"
