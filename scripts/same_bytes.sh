#!/usr/bin/env bash
# Same bytes: run every job with two deform executables and compare what they write.
#
#   bash scripts/same_bytes.sh [options] BEFORE AFTER [SOURCE_TREE]
#
# BEFORE, AFTER  two `deform` executables (e.g. built at the commit before a refactor and after it)
# SOURCE_TREE    the checkout whose jobs are run (default: the one holding this script); it is only
#                read: jobs, outputs, caches and generated inputs all go under the scratch folder
#
# Jobs covered:
#   - every configs/*.json (schema.json excepted);
#   - the jobs the data-gen generators print (bar_triangle.py --method conformal|harmonic|
#     cauchy-green, giraffe.py --method p2p|mls, armadillo_rig.py), run only where they differ from
#     the committed config they make (otherwise the line says which config covers them);
#   - the farm tests' human job (write_job of tests/farm/common.sh).
#   Jobs built inside the C++ tests (tests/cli, tests/pipeline) are not files and are not covered:
#   run those test executables at both commits.
# Each job is copied to the scratch folder with its input paths made absolute and its "output" and
# "cache" fields pointed at a folder of its own per executable, so the two runs share nothing. The
# inputs that data-gen makes (wave strip, bending arm, the armadillo from libcgal-demo) are generated
# into the scratch folder unless SOURCE_TREE/out/data already holds them (then read from there).
#
# Compared per job: the list of files written; every mesh and image by `AFTER diff BEFORE_DIR
# AFTER_DIR --fail 0 --warn 0`; every output file byte for byte (cmp); report.json with the fields
# that differ between runs removed: keys ending in `_ms` or holding `cpu` (timings), `seconds`,
# `tool` (the executable's version string), and the run's own scratch paths replaced by a
# placeholder. One line per job; exit 0 if every job is identical, 1 if any differs or fails to run,
# 2 for bad usage.
#
# Options:
#   --max-frames N  run at most N frames per job, spread evenly over its frames, first and last
#                   included (default 3: a quick check, about 4 minutes here; 0: no cap)
#   --frames SPEC   only the frames of SPEC (e.g. 1-10 or 1,5,9; ranges a-b only) that a job defines,
#                   applied to every job, before --max-frames
#   --full          every frame of every job (no cap; the human jobs have 394 frames each): about
#                   8 minutes on the project's loaded 2-core machine
#   --only REGEX    only the jobs whose name matches (grep -E), e.g. '^configs/horse'
#   --threads N     --threads for both executables (default: deform's own, all cores)
#   --work DIR      scratch folder (default: a new mktemp -d folder); kept after the run, with the
#                   outputs of the jobs that differ (those of identical jobs are removed: a full run
#                   writes about 6.5 GB)
#   --keep          keep the outputs and caches of identical jobs too
#   --keep-going    (default) every job is run even after a difference
#   --ignore-normals  OBJ files that differ in bytes are compared again without their normals (`vn`
#                   lines dropped, face corners `a//n` -> `a` and `a/t/n` -> `a/t`): the check of a
#                   change that adds or drops OBJ normals (issue 16) and nothing else; the line says
#                   how many files were equal only so
set -euo pipefail

usage() { sed -n '2,44p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

max_frames=3
frames_spec=""
only=""
threads=()
work=""
keep=0
ignore_normals=0
while [ $# -gt 0 ]; do
  case "$1" in
    --max-frames) [ $# -ge 2 ] || usage; max_frames="$2"; shift 2 ;;
    --frames) [ $# -ge 2 ] || usage; frames_spec="$2"; shift 2 ;;
    --full) max_frames=0; shift ;;
    --only) [ $# -ge 2 ] || usage; only="$2"; shift 2 ;;
    --threads) [ $# -ge 2 ] || usage; threads=(--threads "$2"); shift 2 ;;
    --work) [ $# -ge 2 ] || usage; work="$2"; shift 2 ;;
    --keep-going) shift ;;
    --keep) keep=1; shift ;;
    --ignore-normals) ignore_normals=1; shift ;;
    -h|--help) usage ;;
    -*) echo "same_bytes: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -eq 2 ] || [ $# -eq 3 ] || usage
case "$max_frames" in ''|*[!0-9]*) echo "same_bytes: --max-frames takes a number" >&2; exit 2 ;; esac
before="$(readlink -f "$1")"
after="$(readlink -f "$2")"
src="$(readlink -f "${3:-$(dirname "$0")/..}")"
for b in "$before" "$after"; do
  [ -x "$b" ] || { echo "same_bytes: $b is not an executable" >&2; exit 2; }
done
[ -d "$src/configs" ] || { echo "same_bytes: $src has no configs/ folder" >&2; exit 2; }
work="${work:-$(mktemp -d "${TMPDIR:-/tmp}/same-bytes.XXXXXX")}"
mkdir -p "$work/jobs" "$work/runs"
work="$(readlink -f "$work")"
helper="$work/same_bytes_helper.py"

cat > "$helper" <<'PY'
"""Job rewriting, frame selection and report comparison for scripts/same_bytes.sh."""
import json, os, re, sys

def absolutize(value, job_dir, data_dir, in_output):
    """Input paths of a job made absolute; ../out/data/... mapped to the inputs' folder."""
    if isinstance(value, dict):
        return {k: absolutize(v, job_dir, data_dir, in_output or k == "output") for k, v in value.items()}
    if isinstance(value, list):
        return [absolutize(v, job_dir, data_dir, in_output) for v in value]
    if isinstance(value, str) and not in_output and not os.path.isabs(value):
        norm = os.path.normpath(os.path.join(job_dir, value))
        src_data = os.path.normpath(os.path.join(os.environ["SRC"], "out", "data"))
        if norm.startswith(src_data + os.sep):
            return os.path.join(data_dir, os.path.relpath(norm, src_data))
        if os.path.exists(norm):
            return norm
    return value

def prepare(job_file, job_dir, data_dir, dest):
    """Write the job for the scratch folder (inputs absolute); print nothing."""
    with open(job_file) as f:
        job = json.load(f)
    job = absolutize(job, job_dir, data_dir, False)
    job.pop("cache", None)
    with open(dest, "w") as f:
        json.dump(job, f, indent=1)

def for_run(job_file, run_dir):
    """The job of one executable: outputs under run_dir/out, report run_dir/report.json, own cache."""
    with open(job_file) as f:
        job = json.load(f)
    out = job.get("output", {})
    for key in ("mesh", "image", "gltf"):
        if key in out:
            out[key] = os.path.join(run_dir, "out", os.path.basename(out[key]))
    out["report"] = os.path.join(run_dir, "report.json")
    job["output"] = out
    job["cache"] = os.path.join(run_dir, "cache")
    with open(os.path.join(run_dir, "job.json"), "w") as f:
        json.dump(job, f, indent=1)

def in_spec(frame, spec):
    for part in spec.split(","):
        m = re.fullmatch(r"(-?\d+)(?:-(-?\d+))?", part.strip())
        if not m:
            sys.exit("same_bytes: --frames: cannot read " + part)
        lo = int(m.group(1)); hi = int(m.group(2)) if m.group(2) else lo
        if lo <= frame <= hi:
            return True
    return False

def select(dry_run_file, spec, cap):
    """Frames of a job from `deform run --dry-run`, filtered by spec and spread to at most cap."""
    frames = []
    with open(dry_run_file) as f:
        for line in f:
            m = re.match(r"frame (-?\d+):", line)
            if m:
                frames.append(int(m.group(1)))
    if spec:
        frames = [f for f in frames if in_spec(f, spec)]
    cap = int(cap)
    if cap and len(frames) > cap:
        if cap == 1:
            frames = [frames[0]]
        else:
            idx = sorted({round(i * (len(frames) - 1) / (cap - 1)) for i in range(cap)})
            frames = [frames[i] for i in idx]
    print(",".join(str(f) for f in frames))

VOLATILE = re.compile(r"(_ms$|cpu|^seconds$|^tool$)")

def clean(value, run_dir):
    if isinstance(value, dict):
        return {k: clean(v, run_dir) for k, v in value.items() if not VOLATILE.search(k)}
    if isinstance(value, list):
        return [clean(v, run_dir) for v in value]
    if isinstance(value, str):
        return value.replace(run_dir, "<RUN>")
    return value

def first_difference(a, b, where=""):
    if type(a) != type(b):
        return f"{where or '/'}: {json.dumps(a)[:80]} vs {json.dumps(b)[:80]}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}/{k}: only in {'after' if k not in a else 'before'}"
            d = first_difference(a[k], b[k], f"{where}/{k}")
            if d:
                return d
        return ""
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}/{i}")
            if d:
                return d
        return ""
    return "" if a == b else f"{where}: {json.dumps(a)[:80]} vs {json.dumps(b)[:80]}"

def reports(before_dir, after_dir):
    """Exit 0 if the two runs' reports agree without their volatile fields, else print where not."""
    docs = []
    for d in (before_dir, after_dir):
        p = os.path.join(d, "report.json")
        if not os.path.exists(p):
            print("no report.json in " + d); sys.exit(1)
        with open(p) as f:
            docs.append(clean(json.load(f), d))
    diff = first_difference(docs[0], docs[1])
    if diff:
        print("report " + diff); sys.exit(1)

def without_normals(path):
    """An OBJ's text without its normals: vn lines dropped, the normal index of face corners removed."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("vn "):
                continue
            if line.startswith("f "):
                corners = []
                for tok in line.split()[1:]:
                    parts = tok.split("/")
                    if len(parts) == 3:  # a//n -> a, a/t/n -> a/t
                        tok = parts[0] if parts[1] == "" else parts[0] + "/" + parts[1]
                    corners.append(tok)
                line = "f " + " ".join(corners) + "\n"
            out.append(line)
    return "".join(out)

def same_without_normals(a, b):
    """Exit 0 if two OBJ files are equal once their normals are removed."""
    sys.exit(0 if without_normals(a) == without_normals(b) else 1)

def same_json(a, b):
    """Exit 0 if two JSON files hold the same value."""
    with open(a) as f, open(b) as g:
        sys.exit(0 if json.load(f) == json.load(g) else 1)

if __name__ == "__main__":
    globals()[sys.argv[1]](*sys.argv[2:])
PY
export SRC="$src"
py() { python3 "$helper" "$@"; }

# Inputs generated by data-gen (never into the source tree).
data="$src/out/data"
if [ ! -f "$data/wave-strip/truth360.obj" ] || [ ! -f "$data/bending-arm/truth135.obj" ] || [ ! -f "$data/armadillo.off" ]; then
  data="$work/data"
  mkdir -p "$data"
  [ -f "$data/wave-strip/truth360.obj" ] || python3 "$src/data-gen/wave_strip.py" "$data/wave-strip" > /dev/null
  [ -f "$data/bending-arm/truth135.obj" ] || python3 "$src/data-gen/bending_arm.py" "$data/bending-arm" > /dev/null
  if [ ! -f "$data/armadillo.off" ] && [ -f /usr/share/doc/libcgal-dev/data.tar.gz ]; then
    tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$data" data/meshes/armadillo.off
    mv "$data/data/meshes/armadillo.off" "$data/armadillo.off" && rm -rf "$data/data"
  fi
fi

# The job list: name, job file, folder its relative paths start from.
names=() files=() dirs=()
add_job() { names+=("$1"); files+=("$2"); dirs+=("$3"); }
for f in "$src"/configs/*.json; do
  [ "$(basename "$f")" = schema.json ] && continue
  add_job "configs/$(basename "$f" .json)" "$f" "$src/configs"
done
gen="$work/generated"
mkdir -p "$gen"
generated() {  # generated NAME COMMAND...: a data-gen job, skipped if equal to a committed config
  local name="$1"; shift
  if ! "$@" > "$gen/$name.json" 2> "$gen/$name.err"; then
    if grep -q ModuleNotFoundError "$gen/$name.err"; then  # e.g. numpy not installed: not a difference
      echo "skip  data-gen/$name: the generator cannot run here: $(tail -1 "$gen/$name.err")"; return
    fi
    echo "FAIL  data-gen/$name: the generator failed: $(tail -1 "$gen/$name.err")"; status=1; return
  fi
  for f in "$src"/configs/*.json; do
    if py same_json "$gen/$name.json" "$f" 2> /dev/null; then
      echo "same  data-gen/$name: is configs/$(basename "$f") (run there)"; return
    fi
  done
  add_job "data-gen/$name" "$gen/$name.json" "$src/configs"
}
status=0
for m in conformal harmonic cauchy-green; do generated "bar_triangle-$m" python3 "$src/data-gen/bar_triangle.py" --method "$m"; done
for m in p2p mls; do generated "giraffe-$m" python3 "$src/data-gen/giraffe.py" --method "$m"; done
# armadillo_rig.py prints the job with the path it is given: give it the one the config uses.
generated armadillo_rig python3 "$src/data-gen/armadillo_rig.py" ../out/data/armadillo.off
if [ -f "$src/tests/farm/common.sh" ]; then
  ( TMPDIR="$gen" && set -- "$after" "$src" && source "$src/tests/farm/common.sh" > /dev/null &&
    write_job "$gen/farm-human.json" "../out/farm-human" && rm -rf "$FARM_TMP" ) &&
    add_job "tests/farm/write_job" "$gen/farm-human.json" "$gen"
fi

run_side() {  # run_side BINARY RUN_DIR FRAMES: exit code of the run, its log in RUN_DIR/log
  local code=0
  "$1" -q "${threads[@]}" run "$2/job.json" --frames "$3" > "$2/log" 2>&1 || code=$?
  return $code
}

t_start=$(date +%s)
for i in "${!names[@]}"; do
  name="${names[$i]}"
  if [ -n "$only" ] && ! grep -qE -- "$only" <<< "$name"; then continue; fi
  slug="${name//\//_}"
  py prepare "${files[$i]}" "${dirs[$i]}" "$data" "$work/jobs/$slug.json"
  rb="$work/runs/$slug/before" ra="$work/runs/$slug/after"
  rm -rf "$work/runs/$slug"
  mkdir -p "$rb" "$ra"
  py for_run "$work/jobs/$slug.json" "$rb"
  py for_run "$work/jobs/$slug.json" "$ra"
  if ! "$after" -q run "$ra/job.json" --dry-run > "$work/runs/$slug/dry-run" 2>&1; then
    echo "FAIL  $name: dry run: $(tail -1 "$work/runs/$slug/dry-run")"; status=1; continue
  fi
  frames="$(py select "$work/runs/$slug/dry-run" "$frames_spec" "$max_frames")"
  if [ -z "$frames" ]; then echo "skip  $name: no frame of --frames $frames_spec"; continue; fi
  t0=$(date +%s)
  cb=0 ca=0
  run_side "$before" "$rb" "$frames" || cb=$?
  run_side "$after" "$ra" "$frames" || ca=$?
  t1=$(date +%s)
  nframes=$(tr ',' '\n' <<< "$frames" | wc -l)
  what=()
  [ "$cb" = "$ca" ] || what+=("exit codes $cb vs $ca")
  [ "$cb" = 0 ] || [ "$cb" != "$ca" ] || what+=("both runs exit $cb (see $rb/log)")
  lb="$(cd "$rb/out" 2> /dev/null && find . -type f ! -name '.*' | sort)" || true
  la="$(cd "$ra/out" 2> /dev/null && find . -type f ! -name '.*' | sort)" || true
  [ "$lb" = "$la" ] || what+=("other files written")
  nfiles=$(grep -c . <<< "$la" || true)
  if [ -d "$rb/out" ] && [ -d "$ra/out" ]; then
    dc=0
    "$after" diff "$rb/out" "$ra/out" --fail 0 --warn 0 > "$work/runs/$slug/diff.txt" 2>&1 || dc=$?
    [ "$dc" = 0 ] || what+=("deform diff exit $dc ($work/runs/$slug/diff.txt)")
    ncmp=0 nnormals=0
    while IFS= read -r f; do
      [ -n "$f" ] && [ -f "$rb/out/$f" ] || continue
      cmp -s "$rb/out/$f" "$ra/out/$f" && continue
      if [ "$ignore_normals" = 1 ] && [ "${f##*.}" = obj ] && py same_without_normals "$rb/out/$f" "$ra/out/$f"; then
        nnormals=$((nnormals + 1))
      else
        ncmp=$((ncmp + 1))
      fi
    done <<< "$la"
    [ "$ncmp" = 0 ] || what+=("$ncmp files differ in bytes")
  else
    what+=("no output folder")
  fi
  rep="$(py reports "$rb" "$ra")" || what+=("$rep")
  if [ ${#what[@]} -eq 0 ]; then
    normals_note=""
    [ "${nnormals:-0}" = 0 ] || normals_note=" ($nnormals OBJ equal without normals)"
    printf 'same  %s: %d frames, %d files%s, report.json (%ss)\n' "$name" "$nframes" "$nfiles" "$normals_note" "$((t1 - t0))"
    [ "$keep" = 1 ] || rm -rf "$work/runs/$slug"
  else
    status=1
    joined="$(printf '%s; ' "${what[@]}")"
    printf 'DIFF  %s: %d frames: %s\n' "$name" "$nframes" "${joined%; }"
  fi
done
echo "same_bytes: $([ $status = 0 ] && echo "every job identical" || echo "DIFFERENCES") in $(( $(date +%s) - t_start )) s; scratch folder $work"
exit $status
