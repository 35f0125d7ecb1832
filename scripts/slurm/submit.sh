#!/usr/bin/env bash
# Submits a thicket experiment to Slurm: a job array of N shards (experiment.sbatch, one CPU
# each, at most M at once) and a merge job that starts when every shard has succeeded
# (--dependency=afterok; cancelled if one fails). docs/cli.md, "Experiments on many machines".
#
#   scripts/slurm/submit.sh --plan config/experiments/paper.yml --out /scratch/paper \
#       --shards 20 [--seeds 40] [--max-running 10] [--thicket build/apps/thicket] \
#       [--no-plots] [--resubmit] [-- more sbatch options, e.g. --partition=short --time=2:00:00]
#
# --resubmit: after shards failed or were cancelled, submits again only the shards that still
# have runs to fly (`thicket experiment --list --shard K/N --out DIR`), then the merge; runs
# already flown are kept. --seeds N: seeds 1..N instead of the plan's (thicket experiment
# --seeds; the shards and the merge all get it). Prints the job ids: "shards JOBID (array ...)" and "merge JOBID".
# The environment is passed on to the jobs: set THICKET_DATA_DIR, THICKET_MODEL, WORKDIR,
# THICKET_ARGS as experiment.sbatch describes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
plan="" out="" shards="" seeds="" max_running="" thicket="${THICKET:-thicket}" resubmit=0 no_plots=0
extra=()
usage() { sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --plan|--out|--shards|--seeds|--max-running|--thicket)
      if [ $# -lt 2 ] || [ -z "$2" ]; then echo "submit.sh: $1 needs a value" >&2; exit 2; fi ;;
  esac
  case "$1" in
    --plan) plan="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --max-running) max_running="$2"; shift 2 ;;
    --thicket) thicket="$2"; shift 2 ;;
    --resubmit) resubmit=1; shift ;;
    --no-plots) no_plots=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage 0 ;;
    *) echo "submit.sh: unknown option $1" >&2; usage ;;
  esac
done
if [ -z "$plan" ] || [ -z "$out" ] || [ -z "$shards" ]; then usage; fi
# thicket experiment --shard takes at most 999999 shards.
case "$shards" in
  '' | *[!0-9]* | 0 | 0* | ???????*) echo "submit.sh: --shards $shards: a count in [1, 999999]" >&2; exit 2 ;;
esac
case "$max_running" in
  '' ) ;;
  *[!0-9]* | 0 | 0*) echo "submit.sh: --max-running $max_running: a count >= 1" >&2; exit 2 ;;
esac
# Absolute paths: the jobs may start in another folder.
PLAN="$(realpath -m "$plan")" OUT="$(realpath -m "$out")" SHARDS="$shards"
if [[ "$thicket" == */* ]]; then thicket="$(realpath -m "$thicket")"; fi
THICKET="$thicket" WORKDIR="${WORKDIR:-$PWD}"
MERGE_ARGS="${MERGE_ARGS:-}" SEEDS="$seeds"
[ "$no_plots" = 1 ] && MERGE_ARGS="$MERGE_ARGS --no-plots"
export PLAN OUT SHARDS SEEDS THICKET WORKDIR MERGE_ARGS
# The plan is checked here (exit 2 naming the key) before anything is queued.
# shellcheck disable=SC2086
(cd "$WORKDIR" && "$THICKET" ${THICKET_ARGS:-} experiment --plan "$PLAN" \
  ${SEEDS:+--seeds "$SEEDS"} --list >/dev/null)

if [ "$resubmit" = 1 ]; then
  todo=()
  for ((k = 0; k < shards; k++)); do
    # shellcheck disable=SC2086
    left="$(cd "$WORKDIR" && "$THICKET" ${THICKET_ARGS:-} experiment --plan "$PLAN" \
      --out "$OUT" ${SEEDS:+--seeds "$SEEDS"} --shard "$k/$shards" --list)"
    [ -n "$left" ] && todo+=("$k")
  done
  array="$(IFS=,; echo "${todo[*]:-}")"
else
  array="0-$((shards - 1))"
fi
# As thicket experiment does: OUT is new, empty or an earlier experiment (it holds runs/).
if [ -d "$OUT" ] && [ -n "$(ls -A "$OUT")" ] && [ ! -d "$OUT/runs" ]; then
  echo "submit.sh: $OUT: exists and is not an earlier experiment (no runs/); choose another --out" >&2
  exit 2
fi
mkdir -p "$OUT/runs" "$OUT/logs"  # runs/: an experiment folder from the start
dependency=()
if [ -n "$array" ]; then
  [ -n "$max_running" ] && array="$array%$max_running"
  shard_job="$(sbatch --parsable --array="$array" --output="$OUT/logs/shard-%a.out" \
    "${extra[@]}" "$here/experiment.sbatch")"
  shard_job="${shard_job%%;*}"
  echo "shards $shard_job (array $array)"
  dependency=(--dependency="afterok:$shard_job" --kill-on-invalid-dep=yes)
else
  echo "shards: none left to fly"
fi
merge_job="$(sbatch --parsable "${dependency[@]}" --output="$OUT/logs/merge.out" \
  "${extra[@]}" "$here/merge.sbatch")"
echo "merge ${merge_job%%;*}"
