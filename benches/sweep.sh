#!/usr/bin/env bash
# The design-study benchmark: the 48-variant spiral sweep of benches/sweep/study.toml (pitch x tube
# diameter x coil diameter) three ways, one after the other on this machine, each into a fresh
# folder: `lampyr sweep` on one thread (one core's throughput), `lampyr sweep` on every core, and
# `lampyr.sweep(client=...)` on a 2-worker Dask LocalCluster (one thread a worker process), in
# ROUNDS rounds. Prints each leg's median variants per second and the ratios, and checks that every
# table is the same bytes. A round took 4 to 5 minutes on two cores.
# Needs the Python package with dask (scripts/test-python builds it into .venv).
# Usage: [ROUNDS=2] [SKIP_ONE_THREAD=1] benches/sweep.sh [STUDY.toml]
set -euo pipefail
cd "$(dirname "$0")/.."
study=${1:-benches/sweep/study.toml}
rounds=${ROUNDS:-2}
python=${LAMPYR_PYTHON:-.venv/bin/python}
# As scripts/test-python builds it (the same features, so nothing is compiled twice).
cargo build --release --locked --bin lampyr >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
seconds() { local start end; start=$(date +%s.%N); "$@" >/dev/null 2>&1; end=$(date +%s.%N); python3 -c "print($end - $start)"; }
# Rounds of the three legs, the order rotating, so that a slow spell of this shared machine does
# not fall on one leg only; each leg's figure is its median over the rounds.
one_s=(); all_s=(); dask_s=()
for round in $(seq 1 "$rounds"); do
  legs=(one all dask)
  shift_by=$(( (round - 1) % 3 ))
  for leg in "${legs[@]:shift_by}" "${legs[@]:0:shift_by}"; do
    dir="$out/$leg-$round"
    case $leg in
      one) [ -n "${SKIP_ONE_THREAD:-}" ] || one_s+=("$(RAYON_NUM_THREADS=1 seconds target/release/lampyr sweep "$study" --out "$dir")") ;;
      all) all_s+=("$(seconds target/release/lampyr sweep "$study" --out "$dir")") ;;
      dask) dask_s+=("$("$python" benches/sweep/on_dask.py "$study" "$dir" 2>/dev/null)") ;;
    esac
  done
done
n=$(($(wc -l < "$out/all-1/sweep.csv") - 1))
failed=$(grep -c ",failed," "$out/all-1/sweep.csv" || true)
for table in "$out"/*/sweep.csv; do cmp "$out/all-1/sweep.csv" "$table"; done
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "$n variants ($failed failed), every sweep.csv identical; medians of $rounds rounds"
python3 - "$n" "${one_s[*]:-nan}" "${all_s[*]}" "${dask_s[*]}" <<'PY'
import statistics, sys
n = int(sys.argv[1])
one, all_, dask = (statistics.median(map(float, a.split())) for a in sys.argv[2:])
print("seconds by round: one thread", sys.argv[2], "| every core", sys.argv[3], "| Dask", sys.argv[4])
print(f"one thread          {one:7.1f} s  {n / one:6.2f} variants/s")
print(f"every core (local)  {all_:7.1f} s  {n / all_:6.2f} variants/s  {one / all_:.2f}x one core")
print(f"Dask, 2 workers     {dask:7.1f} s  {n / dask:6.2f} variants/s  {all_ / dask:.2f}x the local sweep")
PY
