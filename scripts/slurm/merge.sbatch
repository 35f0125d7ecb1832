#!/usr/bin/env bash
# The merge of a thicket experiment flown in shards (scripts/slurm/experiment.sbatch), run by
# scripts/slurm/submit.sh once every shard has succeeded (--dependency=afterok): checks that
# every run is there and was flown with the plan's condition and configuration, then writes
# results.csv, results.json, table.md and the plots into OUT. Missing runs are listed by
# name (exit 2): `submit.sh ... --resubmit` flies their shards again.
# Variables: PLAN, OUT, SEEDS, THICKET, WORKDIR, THICKET_ARGS as for experiment.sbatch;
# MERGE_ARGS, e.g. "--no-plots".
#SBATCH --job-name=thicket-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${PLAN:?PLAN: the plan file}" "${OUT:?OUT: the experiment folder}"
cd "${WORKDIR:-${SLURM_SUBMIT_DIR:-.}}"
# shellcheck disable=SC2086  # THICKET_ARGS and MERGE_ARGS are lists of options
exec "${THICKET:-thicket}" --quiet ${THICKET_ARGS:-} experiment --plan "$PLAN" --out "$OUT" \
  ${SEEDS:+--seeds "$SEEDS"} --merge ${MERGE_ARGS:-}
