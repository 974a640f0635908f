#!/bin/sh
# allan imu end to end on an 8-hour 400 Hz six-axis EuRoC log (11.52 M rows: white + random walk per axis,
# simulated), beside mawk's sum of one column of the same file, 3 runs each, on this machine.
# Usage: benchmarks/imu_end_to_end.sh ALLAN_EXECUTABLE SCRATCH_DIR
set -eu
allan=$1
dir=$2
rows=11520000
mkdir -p "$dir"
log="$dir/imu_8h_400hz.csv"
if [ ! -f "$log" ]; then
  i=0
  for spec in 'white(N=1.7e-4)+rw(K=1.9e-5)' 'white(N=2.1e-4)+rw(K=2.6e-5)' 'white(N=1.5e-4)+rw(K=1.6e-5)' \
              'white(N=2.0e-3)+rw(K=3.0e-4)' 'white(N=2.4e-3)+rw(K=4.0e-4)' 'white(N=1.8e-3)+rw(K=2.5e-4)'; do
    i=$((i + 1))
    "$allan" simulate --model "$spec" --tau0 0.0025 --n "$rows" --seed "$i" --output "$dir/axis$i.txt"
  done
  # ns timestamps from EuRoC's MH_01 start; seq counts in long double, exact at this size.
  seq 1403636579758555392 2500000 $((1403636579758555392 + (rows - 1) * 2500000)) > "$dir/time.txt"
  {
    echo '#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]'
    paste -d, "$dir/time.txt" "$dir/axis1.txt" "$dir/axis2.txt" "$dir/axis3.txt" "$dir/axis4.txt" "$dir/axis5.txt" "$dir/axis6.txt"
  } > "$log"
  rm -f "$dir"/axis?.txt "$dir/time.txt"
fi
ls -l "$log"
for run in 1 2 3; do
  start=$(date +%s.%N)
  mawk -F, '{ s += $2 } END { print s }' "$log" >/dev/null
  end=$(date +%s.%N)
  echo "mawk sum of one column, run $run: $(awk "BEGIN { print $end - $start }") s"
done
for run in 1 2 3; do
  /usr/bin/time -f "allan imu, run $run: %e s, %M KB peak" "$allan" imu --input "$log" >/dev/null
done
