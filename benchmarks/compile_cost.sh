#!/bin/sh
# What including allan costs a consumer's translation unit: for each header, a file with only that
# #include and an empty main, compiled (-c, -O2, C++17) as a user's project would, against <Eigen/Dense> in
# the same run; then two files that call a kernel (what a filter's source pays to compute one curve).
# Prints the best wall time of RUNS compilations, the peak memory, and the ratio to Eigen.
#
#   benchmarks/compile_cost.sh [INCLUDE_DIR [GENERATED_INCLUDE_DIR]]
#
# INCLUDE_DIR defaults to this tree's include/, GENERATED_INCLUDE_DIR (allan/version.hpp) to build/release/include.
# CXX (default c++), RUNS (default 5) and EIGEN_INCLUDE (default /usr/include/eigen3) may be set.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
include=${1:-$here/include}
generated=${2:-$here/build/release/include}
cxx=${CXX:-c++}
runs=${RUNS:-5}
eigen=${EIGEN_INCLUDE:-/usr/include/eigen3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# best_of HEADER: "seconds peak_KB" of the fastest of $runs compilations of a file including HEADER
# (or, with a second argument, of a file holding that source).
best_of() {
    if [ $# -gt 1 ]; then printf '%s\n' "$2" > "$work/tu.cpp"; else printf '#include <%s>\nint main() {}\n' "$1" > "$work/tu.cpp"; fi
    best=""
    i=0
    while [ "$i" -lt "$runs" ]; do
        /usr/bin/time -f "%e %M" -o "$work/time" "$cxx" -std=c++17 -O2 -I"$include" -I"$generated" -isystem "$eigen" \
            -c "$work/tu.cpp" -o "$work/tu.o"
        if [ -z "$best" ] || awk -v a="$(cut -d' ' -f1 "$work/time")" -v b="${best%% *}" 'BEGIN { exit !(a < b) }'; then
            best=$(cat "$work/time")
        fi
        i=$((i + 1))
    done
    echo "$best"
}

eigen_cost=$(best_of Eigen/Dense)
printf '%-28s %8s %9s %8s\n' header seconds "peak MB" "×Eigen"
for h in Eigen/Dense allan/variance.hpp allan/allan.hpp allan/fit.hpp allan/kalman.hpp allan/simulate.hpp \
         allan/psd.hpp allan/theo.hpp allan/online_allan.hpp; do
    if [ "$h" = Eigen/Dense ]; then cost=$eigen_cost; else cost=$(best_of "$h"); fi
    echo "$h $cost ${eigen_cost%% *}" | awk '{ printf "%-28s %8.2f %9.0f %8.2f\n", $1, $2, $3 / 1024, $2 / $4 }'
done

# A call of each kind: one statistic by its function, and any statistic by name (deviation.hpp).
oadev_call='#include <allan/variance.hpp>
#include <vector>
int main() {
    std::vector<double> y(1000, 1.0);
    return static_cast<int>(allan::overlapping_avar(y, 1.0, allan::TauGrid::octave(), allan::DataKind::rate,
                                                    allan::IntervalOptions::at(0.683)).points.size());
}'
by_name_call='#include <allan/deviation.hpp>
#include <vector>
int main() {
    std::vector<double> y(1000, 1.0);
    return static_cast<int>(allan::statistic_curve(allan::Statistic::oadev, y, 1.0, allan::TauGrid::octave()).points.size());
}'
for name in call:overlapping_avar call:statistic_curve; do
    if [ "$name" = call:overlapping_avar ]; then cost=$(best_of "$name" "$oadev_call"); else cost=$(best_of "$name" "$by_name_call"); fi
    echo "$name $cost ${eigen_cost%% *}" | awk '{ printf "%-28s %8.2f %9.0f %8.2f\n", $1, $2, $3 / 1024, $2 / $4 }'
done
