#!/usr/bin/env bash
# mpi-speedup.sh [SCANPLANE] -- the speed-up of `mpirun -np 2 scanplane
# render` over one process (one thread each) on the built-in tumbling cubes
# (12 frames), Mark I lines at 32768 samples: the runs alternate (1, 2, 1, 2,
# ...) so that a change in the machine's load falls on both; prints each
# run's wall time, the medians, their ratio and the load average
# (docs/mpi.md).  REPEAT=N runs each N times (default 3).
set -euo pipefail
sp=${1:-build/scanplane}
repeat=${REPEAT:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_MCA_plm_rsh_agent= OMPI_MCA_btl=self,vader
args=(render -o "$work/out" --threads 1 -q --set preset=mark1 --set samples=32768)
wall() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N); awk "BEGIN {printf \"%.2f\", $t1 - $t0}"; }
one=() two=()
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 0; i < repeat; i++)); do
  one+=("$(wall "$sp" "${args[@]}")")
  two+=("$(wall mpirun --allow-run-as-root --oversubscribe --bind-to none -np 2 "$sp" "${args[@]}")")
  echo "run $((i + 1)): 1 process ${one[-1]} s, 2 processes ${two[-1]} s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
m1=$(median "${one[@]}") m2=$(median "${two[@]}")
echo "median: 1 process $m1 s, 2 processes $m2 s, speed-up $(awk "BEGIN {printf \"%.2f\", $m1 / $m2}")"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
