#!/usr/bin/env bash
# The radiosity benchmark: a 4 m x 4 m x 3 m room of about 20,000 patches (0.0625 m) with a
# 10,356-triangle spiral lamp (23 W preset, 12 quadrilaterals around the tube), solved to a relative
# residual of 1e-4 with Gauss-Seidel sweeps. Prints the wall-clock time, the peak memory and the
# solve's own figures. Usage: benches/room.sh [PATCH_SIZE_M] [SEGMENTS_AROUND]
set -euo pipefail
cd "$(dirname "$0")/.."
patch=${1:-0.0625}
segments=${2:-12}
cargo build --release --locked -p lampyr-cli >/dev/null
out=$(mktemp -d)
/usr/bin/time -f "wall %e s, user %U s, system %S s, peak memory %M KiB" \
  target/release/lampyr room --patch-size "$patch" --segments-around "$segments" --out "$out" \
  > "$out/summary.txt" 2> "$out/stderr.txt"
grep -E "^lampyr: radiosity:|^wall" "$out/stderr.txt"
grep -E "^lamp |^energy|^work-plane|direct only" "$out/summary.txt"
python3 - "$out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("timings_s:", {k: round(v, 2) for k, v in r["timings_s"].items()})
PY
rm -rf "$out"
