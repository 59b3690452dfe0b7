#!/bin/bash
# One ashlar batch run as a Slurm job array: task k runs shard k of the array (ashlar reads
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT), all writing under a
# shared directory; then merge once, e.g. as a dependent job:
#   jid=$(sbatch --parsable deploy/slurm/array.sbatch)
#   sbatch --dependency=afterok:$jid --wrap "ashlar batch merge $PWD/ashlar-out"
# A requeued (preempted) task skips the jobs it finished before.
#SBATCH --job-name=ashlar-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=ashlar-%A_%a.log
## On GPU partitions: one GPU a task instead of the CPU driver.
##SBATCH --gres=gpu:1
set -euo pipefail
export LP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-4}
exec ashlar batch run deploy/example.toml --out "${ASHLAR_OUT:-$PWD/ashlar-out}"
