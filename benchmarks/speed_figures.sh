#!/bin/sh
# Every speed figure of benchmarks/README.md ("Speed in one run") beside its reference, timed in one run on
# this machine: the kernels with numpy's AllanTools method before and after them, the readers with mawk's
# sum of the same file, the binary reader with numpy's fromfile + the same method, `analyze` of a 1e6-epoch
# RTKLIB file. Needs python3-numpy, mawk and GNU time (Debian packages).
# Usage: speed_figures.sh BUILD_DIR SCRATCH_DIR   (BUILD_DIR: a Release build with ALLAN_BUILD_BENCHMARKS=ON)
set -eu
build=$1
dir=$2
allan=$build/allan
here=$(dirname "$0")
mkdir -p "$dir"

echo "== machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(date -u '+%Y-%m-%d %H:%M') UTC"

# Three runs of a command: wall seconds and peak resident MB of each.
three_runs() {
  what=$1
  shift
  for run in 1 2 3; do
    /usr/bin/time -f "%e %M" -o "$dir/time.txt" "$@" >/dev/null
    read -r wall kb <"$dir/time.txt"
    echo "$what, run $run: $wall s, $((kb / 1024)) MB peak"
  done
}

echo "== numpy reference (before the kernels)"
/usr/bin/python3 "$here/numpy_oadev_reference.py"
echo "== kernels (median of 5, randomly interleaved)"
"$build/benchmarks/variance_benchmark" \
  --benchmark_filter='BM_OverlappingAvarOctave/10000000$|BM_OverlappingAvarOctaveWithIntervals/10000000$|OctavePath/n:10000000/path:[12]|IntervalsThreads/n:10000000|BM_OverlappingAvarAllTaus/|OnePassFloor' \
  --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true 2>&1 |
  grep -E '_median|^CPU|L3'
echo "== numpy reference (after the kernels)"
/usr/bin/python3 "$here/numpy_oadev_reference.py"

text="$dir/white_2e7.txt"
binary="$dir/white_3e7.f64"
three_runs "allan simulate 2e7 values to text" "$allan" simulate --model 'white(N=1)' --tau0 1 --n 20000000 --seed 1 --output "$text"
three_runs "mawk sum of the 2e7 lines" mawk '{ s += $1 } END { print s }' "$text"
three_runs "allan dev on the 2e7-line text" "$allan" dev --input "$text"
[ -f "$binary" ] || "$allan" simulate --model 'white(N=1)' --tau0 1 --n 30000000 --seed 2 --output "$binary"
three_runs "numpy fromfile + oadev of the 3e7 .f64" /usr/bin/python3 -B -c "
import sys, numpy as np
sys.path.insert(0, '$here')
from numpy_oadev_reference import oadev, octave
y = np.fromfile('$binary', dtype='<f8')
oadev(y, 1.0, octave(len(y)))
"
three_runs "allan dev on the 3e7 .f64" "$allan" dev --input "$binary"
three_runs "allan dev --stream on the 3e7 .f64" "$allan" dev --stream --input "$binary"
echo "allan dev --taus all on the 2e7-line text (refused with its estimate):"
"$allan" dev --taus all --input "$text" 2>&1 | head -1 || true

# 1e6 epochs at 1 s of an RTKLIB ENU-baseline solution: white + random walk + Gauss–Markov per axis, flicker on U.
pos="$dir/big.pos"
if [ ! -f "$pos" ]; then
  "$allan" simulate --model 'white(N=0.003) + rw(K=0.0002) + gm(tc=300, sigma=0.004)' --tau0 1 --n 1000000 --seed 3 --output "$dir/e.txt"
  "$allan" simulate --model 'white(N=0.003) + rw(K=0.0002) + gm(tc=200, sigma=0.005)' --tau0 1 --n 1000000 --seed 4 --output "$dir/n.txt"
  "$allan" simulate --model 'white(N=0.008) + flicker(B=0.002) + gm(tc=600, sigma=0.01)' --tau0 1 --n 1000000 --seed 5 --output "$dir/u.txt"
  {
    echo '% (e/n/u-baseline=WGS84,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)'
    echo '%  GPST          e-baseline(m)  n-baseline(m)  u-baseline(m)   Q  ns   sde(m)   sdn(m)   sdu(m)  sden(m)  sdnu(m)  sdue(m) age(s)  ratio'
    paste "$dir/e.txt" "$dir/n.txt" "$dir/u.txt" | mawk '{
      k = NR - 1
      printf "%d %10.3f %14.4f %14.4f %14.4f   1  12   0.0030   0.0030   0.0080   0.0000   0.0000   0.0000   0.00  999.9\n",
             1875 + int(k / 604800), k % 604800, $1, $2, $3 }'
  } >"$pos"
fi
three_runs "allan analyze of the 1e6-epoch RTKLIB file" "$allan" analyze --input "$pos" --ref mean
