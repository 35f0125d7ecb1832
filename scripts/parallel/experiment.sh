#!/usr/bin/env bash
# A thicket experiment in N shards with GNU parallel, on this machine or over ssh on several
# (docs/cli.md, "Experiments on many machines"), then the merge:
#
#   scripts/parallel/experiment.sh --plan config/experiments/paper.yml --out out/paper \
#       --shards 8 [--seeds 40] [--jobs 2] [--hosts h1,h2,...] [--thicket build/apps/thicket] \
#       [--no-plots]
#
# which runs, in short,
#   parallel -j J thicket experiment --plan P --out DIR --shard {}/N --jobs 1 ::: $(seq 0 N-1)
#   thicket experiment --plan P --out DIR --merge
# --seeds N: seeds 1..N instead of the plan's (thicket experiment --seeds), for every shard
# and the merge. --jobs: shards at once per machine (default: its cores). --hosts: ssh logins
# for parallel's --sshlogin (":" is this machine); then DIR and the plan's files must have the
# same paths on every host (a shared file system) and thicket must be installed there. A shard
# that fails stops the others (--halt soon,fail=1); the same command again resumes where they
# stopped. DIR/logs/parallel-<UTC time>.joblog: each shard's start, wall time and status.
# GNU parallel asks to be cited in publications that use it (parallel --citation); --will-cite
# below only keeps its notice out of scripted runs.
set -euo pipefail
plan="" out="" shards="" seeds=() jobs="" hosts="" thicket="${THICKET:-thicket}" merge_args=()
usage() { sed -n '2,19p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit "${1:-2}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --plan|--out|--shards|--seeds|--jobs|--hosts|--thicket)
      if [ $# -lt 2 ] || [ -z "$2" ]; then
        echo "parallel/experiment.sh: $1 needs a value" >&2; exit 2
      fi ;;
  esac
  case "$1" in
    --plan) plan="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --seeds) seeds=(--seeds "$2"); shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --hosts) hosts="$2"; shift 2 ;;
    --thicket) thicket="$2"; shift 2 ;;
    --no-plots) merge_args+=(--no-plots); shift ;;
    -h|--help) usage 0 ;;
    *) echo "parallel/experiment.sh: unknown option $1" >&2; usage ;;
  esac
done
if [ -z "$plan" ] || [ -z "$out" ] || [ -z "$shards" ]; then usage; fi
# thicket experiment --shard takes at most 999999 shards.
case "$shards" in
  '' | *[!0-9]* | 0 | 0* | ???????*) echo "experiment.sh: --shards $shards: a count in [1, 999999]" >&2; exit 2 ;;
esac
case "$jobs" in  # GNU parallel's forms: N, +N, -N, N%
  '' | [0-9]* | +[0-9]* | -[0-9]* ) ;;
  *) echo "experiment.sh: --jobs $jobs: a GNU parallel job count (N, +N, -N or N%)" >&2; exit 2 ;;
esac
plan="$(realpath -m "$plan")" out="$(realpath -m "$out")"
if [[ "$thicket" == */* ]]; then thicket="$(realpath -m "$thicket")"; fi
# --quote: the command's words reach thicket as they are (paths with spaces or $ signs).
opts=(--will-cite --quote --halt "soon,fail=1" --line-buffer)
[ -n "$jobs" ] && opts+=(--jobs "$jobs")
[ -n "$hosts" ] && opts+=(--sshlogin "$hosts" --workdir "$PWD")
"$thicket" experiment --plan "$plan" "${seeds[@]}" --list >/dev/null  # a bad plan stops here (exit 2)
# As thicket experiment does: DIR is new, empty or an earlier experiment (it holds runs/).
if [ -d "$out" ] && [ -n "$(ls -A "$out")" ] && [ ! -d "$out/runs" ]; then
  echo "parallel/experiment.sh: $out: exists and is not an earlier experiment (no runs/); choose another --out" >&2
  exit 2
fi
# Each shard's start, wall time and exit status (parallel's --joblog), one file per start.
mkdir -p "$out/runs" "$out/logs"  # runs/: an experiment folder from the start
opts+=(--joblog "$out/logs/parallel-$(date -u +%Y%m%dT%H%M%SZ).joblog")
parallel "${opts[@]}" "$thicket" --quiet experiment --plan "$plan" --out "$out" "${seeds[@]}" \
  --shard "{}/$shards" --jobs 1 ::: $(seq 0 $((shards - 1)))
"$thicket" --quiet experiment --plan "$plan" --out "$out" "${seeds[@]}" --merge "${merge_args[@]}"
