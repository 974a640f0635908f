#!/bin/sh
# The reference figures benchmarks/README.md sets ours beside, timed on this machine in this run:
# numpy (AllanTools' method) for the kernels, mawk's sum of a file for the readers. Needs python3-numpy
# and mawk (Debian packages); `allan` (the built command) writes the series.
# Usage: references.sh ALLAN_EXECUTABLE SCRATCH_DIR
set -eu
allan=$1
dir=$2
mkdir -p "$dir"
here=$(dirname "$0")
if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  /usr/bin/python3 "$here/numpy_oadev_reference.py"
else
  echo "numpy reference skipped: apt-get install python3-numpy"
fi
text="$dir/white_2e7.txt"
[ -f "$text" ] || "$allan" simulate --model 'white(N=1)' --tau0 1 --n 20000000 --seed 1 --output "$text"
for run in 1 2 3; do
  start=$(date +%s.%N)
  mawk '{ s += $1 } END { print s }' "$text" >/dev/null
  end=$(date +%s.%N)
  echo "mawk sum of 2e7 lines, run $run: $(awk "BEGIN { print $end - $start }") s"
done
