# Sourced by the farm tests: a copy of the human's 394-frame job (configs/human-poisson.json) whose
# outputs, report and cache go under a temporary folder, and comparison helpers.
set -euo pipefail
DEFORM="$1"
SRC="$2"
FARM_TMP="$(mktemp -d "${TMPDIR:-/tmp}/deform-farm.XXXXXX")"
DATA="$SRC/data/skinning/context-aware"
for f in rest.obj skeleton.tgf handles.dmat pose.dmat; do
  [ -f "$DATA/$f" ] || { echo "FAIL: missing $DATA/$f"; exit 1; }
done

fail() { echo "FAIL: $*"; exit 1; }

# write_job FILE OUTDIR: the human job writing OUTDIR/human.####.obj and OUTDIR/report.json.
write_job() {
  cat > "$1" <<JOB
{ "kind": "skeletal",
  "rest": "$DATA/rest.obj", "skeleton": "$DATA/skeleton.tgf", "handles": "$DATA/handles.dmat",
  "poses": { "dmat": "$DATA/pose.dmat" },
  "method": "poisson", "pin": "translation",
  "output": { "mesh": "$2/human.####.obj", "report": "$2/report.json" } }
JOB
}

# same_frames REF OUT FIRST LAST: every frame FIRST..LAST of OUT byte-identical to REF's.
same_frames() {
  local f name
  for f in $(seq "$3" "$4"); do
    name="$(printf 'human.%04d.obj' "$f")"
    [ -f "$2/$name" ] || fail "$2/$name is missing"
    cmp -s "$1/$name" "$2/$name" || fail "$2/$name differs from the single-process run's"
  done
}

# no_temporaries DIR...: no `.NAME.tmp-PID-N` left.
no_temporaries() {
  local left
  left="$(find "$@" -name '.*.tmp-*' 2>/dev/null || true)"
  [ -z "$left" ] || fail "temporaries left behind: $left"
}

# count_frames DIR
count_frames() { find "$1" -maxdepth 1 -name 'human.*.obj' 2>/dev/null | wc -l; }
