#!/usr/bin/env bash
# The design-study benchmark: the 48-variant spiral sweep of benches/sweep/study.toml (pitch x tube
# diameter x coil diameter) three ways, one after the other on this machine, each into a fresh
# folder: `lampyr sweep` on one thread (one core's throughput), `lampyr sweep` on every core, and
# `lampyr.sweep(client=...)` on a 2-worker Dask LocalCluster (one thread a worker process). Prints
# variants per second and the ratios, and checks that the three tables are the same bytes.
# Needs the Python package with dask (scripts/test-python builds it into .venv).
# Usage: benches/sweep.sh [STUDY.toml]   (SKIP_ONE_THREAD=1 leaves out the one-thread leg)
set -euo pipefail
cd "$(dirname "$0")/.."
study=${1:-benches/sweep/study.toml}
python=${LAMPYR_PYTHON:-.venv/bin/python}
# As scripts/test-python builds it (the same features, so nothing is compiled twice).
cargo build --release --locked --bin lampyr >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
seconds() { local start end; start=$(date +%s.%N); "$@" >/dev/null 2>&1; end=$(date +%s.%N); python3 -c "print($end - $start)"; }
if [ -n "${SKIP_ONE_THREAD:-}" ]; then
  one=nan
else
  one=$(RAYON_NUM_THREADS=1 seconds target/release/lampyr sweep "$study" --out "$out/one")
fi
all=$(seconds target/release/lampyr sweep "$study" --out "$out/all")
dask=$("$python" benches/sweep/on_dask.py "$study" "$out/dask" 2>/dev/null)
n=$(($(wc -l < "$out/all/sweep.csv") - 1))
failed=$(grep -c ",failed," "$out/all/sweep.csv" || true)
[ -z "${SKIP_ONE_THREAD:-}" ] && cmp "$out/one/sweep.csv" "$out/all/sweep.csv"
cmp "$out/all/sweep.csv" "$out/dask/sweep.csv"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "$n variants ($failed failed), the three sweep.csv files identical"
python3 - "$n" "$one" "$all" "$dask" <<'PY'
import sys
n, one, all_, dask = int(sys.argv[1]), *map(float, sys.argv[2:])
print(f"one thread          {one:7.1f} s  {n / one:6.2f} variants/s")
print(f"every core (local)  {all_:7.1f} s  {n / all_:6.2f} variants/s  {one / all_:.2f}x one core")
print(f"Dask, 2 workers     {dask:7.1f} s  {n / dask:6.2f} variants/s  {all_ / dask:.2f}x the local sweep")
PY
