#!/usr/bin/env bash
# One shard of a thicket experiment per task of a Slurm job array (docs/cli.md, "Experiments
# on many machines"): task K of an array of N runs `thicket experiment --shard K/N`, one CPU
# per task (OpenCV runs single-threaded, as in every experiment). scripts/slurm/submit.sh
# submits it with the array and the variables below; by hand:
#   PLAN=config/experiments/paper.yml OUT=/scratch/paper SHARDS=20 \
#     sbatch --array=0-19%10 scripts/slurm/experiment.sbatch
# Variables (exported to the job; Slurm passes the submitting environment on):
#   PLAN              plan file (required)
#   OUT               experiment folder shared by every task (required; NFS or scratch)
#   SHARDS            N, the number of shards, the array being 0..N-1 (required)
#   THICKET           the thicket binary (default: thicket on PATH)
#   WORKDIR           folder the plan's relative paths are read from, e.g. the depth model
#                     out/model/depth.yml (default: where sbatch was called)
#   THICKET_DATA_DIR  external data (stem maps, aerial images) for ${THICKET_DATA_DIR} in plans
#   THICKET_MODEL     a depth model, for plans that name it as model_path: ${THICKET_MODEL}
#   SEEDS             N: seeds 1..N instead of the plan's (set by submit.sh --seeds)
#   THICKET_ARGS      options before the subcommand, e.g. "--config my.yml --set k=v"
#SBATCH --job-name=thicket-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${PLAN:?PLAN: the plan file}" "${OUT:?OUT: the experiment folder}"
: "${SHARDS:?SHARDS: the number of shards}"
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-$((SHARDS - 1))}"
cd "${WORKDIR:-${SLURM_SUBMIT_DIR:-.}}"
export OMP_NUM_THREADS=1
# shellcheck disable=SC2086  # THICKET_ARGS is a list of options
exec "${THICKET:-thicket}" --quiet ${THICKET_ARGS:-} experiment --plan "$PLAN" --out "$OUT" \
  ${SEEDS:+--seeds "$SEEDS"} --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --jobs 1
