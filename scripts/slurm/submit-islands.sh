#!/usr/bin/env bash
# Runs cgpip islands on a Slurm allocation: writes a batch script and submits it with sbatch.
#
#   scripts/slurm/submit-islands.sh --nodes 4 --cpus-per-task 16 --server-host login1
#   scripts/slurm/submit-islands.sh --nodes 2 --server /scratch/me/jobs.db      # the server on the first node
#
# Each node runs one `cgpip island --threads $SLURM_CPUS_PER_TASK` through srun. Cyclone DDS gets the
# allocation's nodes (and --server-host) as unicast peers, as multicast is usually off on HPC networks.
# The job is requeueable: a preempted or requeued job starts again and its islands rejoin under new ids.
# `scancel JOB` sends SIGTERM: the islands finish their generation, leave, and the server shares their jobs
# among the islands left. Everything after `--` goes to sbatch as it is (--account, --qos, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

usage() {
  sed -n '2,11s/^# \{0,1\}//p' "$0"
  cat << 'TXT'

Options:
  --nodes N            nodes, one island process each (default 1)
  --cpus-per-task C    CPUs per node, one island each (default 1)
  --time T             wall time limit, as sbatch takes it (default: the partition's)
  --partition P        partition (default: the cluster's default)
  --domain D           DDS domain id shared with the server and its clients (default 0)
  --server DB          also run `cgpip server --db DB` on the first node
  --server-host HOST   where the server runs, when not in this allocation; comma-separated for several
  --cache-mb M         node-result cache per island process (default 1024; 0: none)
  --cgpip PATH         the cgpip binary, as the nodes see it (default: `command -v cgpip`)
  --workdir DIR        for the batch script, DDS configurations and the Slurm log (default ./cgpip-slurm)
  --dry-run            write the batch script and print its path; do not submit
  -h, --help           this text
TXT
}

nodes=1 cpus=1 time_limit="" partition="" domain=0 server_db="" server_host="" cache_mb=1024
cgpip_bin="" workdir="$PWD/cgpip-slurm" dry_run=0
sbatch_extra=()
die() { echo "submit-islands: $*" >&2; exit 2; }
need() { [[ $# -ge 2 && -n $2 ]] || die "$1 needs a value"; }
while [[ $# -gt 0 ]]; do
  case $1 in
    --nodes) need "$@"; nodes=$2; shift 2 ;;
    --cpus-per-task) need "$@"; cpus=$2; shift 2 ;;
    --time) need "$@"; time_limit=$2; shift 2 ;;
    --partition) need "$@"; partition=$2; shift 2 ;;
    --domain) need "$@"; domain=$2; shift 2 ;;
    --server) need "$@"; server_db=$2; shift 2 ;;
    --server-host) need "$@"; server_host=$2; shift 2 ;;
    --cache-mb) need "$@"; cache_mb=$2; shift 2 ;;
    --cgpip) need "$@"; cgpip_bin=$2; shift 2 ;;
    --workdir) need "$@"; workdir=$2; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    -h | --help) usage; exit 0 ;;
    --) shift; sbatch_extra=("$@"); break ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
for n in nodes cpus domain cache_mb; do [[ ${!n} =~ ^[0-9]+$ ]] || die "--${n//_/-} must be a whole number, not '${!n}'"; done
((nodes >= 1)) || die "--nodes must be at least 1"
((cpus >= 1 && cpus <= 256)) || die "--cpus-per-task must be 1..256 (islands per process)"
[[ -n $cgpip_bin ]] || cgpip_bin=$(command -v cgpip) || die "no cgpip on PATH; give --cgpip PATH"
cgpip_bin=$(readlink -f "$cgpip_bin")
[[ -x $cgpip_bin ]] || die "$cgpip_bin is not an executable"
mkdir -p "$workdir"
workdir=$(cd "$workdir" && pwd)
[[ -z $server_db ]] || server_db=$(readlink -f "$server_db")

script="$workdir/cgpip-islands.sbatch"
{
  echo "#!/bin/bash"
  echo "# Written by scripts/slurm/submit-islands.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ)."
  echo "#SBATCH --job-name=cgpip-islands"
  echo "#SBATCH --nodes=$nodes"
  echo "#SBATCH --ntasks-per-node=1"
  echo "#SBATCH --cpus-per-task=$cpus"
  echo "#SBATCH --requeue"
  echo "#SBATCH --open-mode=append"
  echo "#SBATCH --output=$workdir/slurm-%j.out"
  [[ -z $time_limit ]] || echo "#SBATCH --time=$time_limit"
  [[ -z $partition ]] || echo "#SBATCH --partition=$partition"
  printf 'CGPIP=%q\nDOMAIN=%q\nWORKDIR=%q\nTHREADS=%q\nCACHE_MB=%q\nSERVER_DB=%q\nEXTRA_PEERS=%q\n' \
    "$cgpip_bin" "$domain" "$workdir" "$cpus" "$cache_mb" "$server_db" "$server_host"
  cat "$here/islands-body.sh"
} > "$script"

if ((dry_run)); then
  echo "$script"
  exit 0
fi
command -v sbatch > /dev/null || die "no sbatch on PATH (is this a Slurm login node?)"
job=$(sbatch --parsable "${sbatch_extra[@]}" "$script") || die "sbatch refused $script"
job=${job%%;*}
echo "submitted Slurm job $job: $nodes node(s) x $cpus island(s); log $workdir/slurm-$job.out" >&2
echo "$job"
