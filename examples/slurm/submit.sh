#!/usr/bin/env bash
# Runs a janus sweep on a Slurm cluster: a job array with one shard per task, then a merge job
# that starts when every shard has ended and writes OUTDIR/report.json (and report.csv), the same
# bytes as an unsharded `janus sweep SWEEP.ron --report`. Prints the merge job's id.
#
#   examples/slurm/submit.sh SWEEP.ron SHARDS OUTDIR
#
# The janus binary is $JANUS if set, else `janus` on PATH, else target/debug/janus of this
# checkout (build it first: `cargo build`). OUTDIR must be on a file system every node sees.
# A shard that disagrees exits 1. A shard cut short (its time limit, pre-emption: Slurm sends
# SIGTERM) writes the members it finished, and its journal (shard-K.json.journal) holds them even
# after a SIGKILL. The merge job runs after every shard ends however it ended (afterany) and
# refuses an incomplete set, naming the missing members (exit 2, see OUTDIR/merge.log). Running
# this same command again resumes: each shard with a report or journal in OUTDIR runs only the
# members it has not finished (`janus sweep --resume`); a finished shard rewrites its report as
# it was. Extra sbatch options go in the environment, e.g. SBATCH_TIMELIMIT=02:00:00.
set -euo pipefail

if [ $# -ne 3 ]; then
    echo "usage: $0 SWEEP.ron SHARDS OUTDIR" >&2
    exit 2
fi
sweep=$(realpath "$1")
shards=$2
outdir=$3
case "$shards" in
    '' | *[!0-9]* | 0) echo "$0: SHARDS must be a whole number >= 1, got '$shards'" >&2; exit 2 ;;
esac
[ -f "$sweep" ] || { echo "$0: $1: no such sweep file" >&2; exit 2; }

if [ -n "${JANUS:-}" ]; then
    janus=$JANUS
elif command -v janus >/dev/null; then
    janus=$(command -v janus)
else
    janus=$(realpath "$(dirname "$0")/../../target/debug/janus")
fi
[ -x "$janus" ] || { echo "$0: no janus binary at $janus (set JANUS or run cargo build)" >&2; exit 2; }

mkdir -p "$outdir"
outdir=$(realpath "$outdir")

# One shard per array task; each runs its members on the cores Slurm gives it, resuming what an
# earlier submission of the same sweep left in OUTDIR.
cat >"$outdir/shard.sh" <<EOF
#!/usr/bin/env bash
report="$outdir/shard-\$SLURM_ARRAY_TASK_ID.json"
output=(--report "\$report")
if [ -e "\$report" ] || [ -e "\$report.journal" ]; then
    output=(--resume "\$report")
fi
exec "$janus" sweep "$sweep" --shard "\$SLURM_ARRAY_TASK_ID/$shards" --jobs "\${SLURM_CPUS_ON_NODE:-1}" "\${output[@]}"
EOF
array=$(sbatch --parsable --job-name=janus-sweep --array="1-$shards" \
    --output="$outdir/shard-%a.log" --open-mode=append "$outdir/shard.sh")
array=${array%%;*}

shard_reports=""
for k in $(seq 1 "$shards"); do
    shard_reports="$shard_reports \"$outdir/shard-$k.json\""
done
merge=$(sbatch --parsable --job-name=janus-merge --dependency="afterany:$array" \
    --output="$outdir/merge.log" \
    --wrap="\"$janus\" merge $shard_reports --report \"$outdir/report.json\" --csv \"$outdir/report.csv\"")
echo "${merge%%;*}"
