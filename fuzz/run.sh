#!/usr/bin/env bash
# Builds the libFuzzer harnesses (the fuzz preset) and runs each for a fixed time on a copy of the bundled
# data as seed corpus. Any crash, leak or sanitizer report fails. Usage: fuzz/run.sh [SECONDS_EACH]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for fuzzer in rtklib_pos nmea pbo_pos ubx imu_log; do
  corpus="$work/$fuzzer"
  mkdir -p "$corpus"
  # Small seeds: the first lines of each bundled solution file (uncompressed), and the synthetic UBX
  # files (tests/data/gnss/SOURCE-ubx-seeds.md), one of them UBX frames and NMEA mixed, for every reader.
  for f in tests/data/gnss/* tests/data/imu/*; do
    case "$f" in
      *.gz) gzip -dc "$f" | head -c 4096 > "$corpus/$(basename "$f" .gz)" || true ;;
      *.md|*LICENSE*) ;;
      *) head -c 4096 "$f" > "$corpus/$(basename "$f")" ;;
    esac
  done
  echo "fuzzing $fuzzer for $seconds s"
  "build/fuzz/fuzz/${fuzzer}_fuzz" -max_total_time="$seconds" -max_len=8192 -rss_limit_mb=2048 \
    -artifact_prefix="$work/" "$corpus" 2>&1 | tail -n 3
done
