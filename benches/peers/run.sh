#!/usr/bin/env bash
# The peer benchmark: lampyr against Radiance (pyradiance), pyviewfactor and Embree (embreex).
# Creates benches/peers/.venv from PyPI, builds lampyr in release mode, runs every case in every
# tool in alternation and writes the tables into docs/benchmarks.md (between the peers markers)
# and the raw output into benches/runs/<date>-<machine>/peers/.
# Usage: benches/peers/run.sh [--rounds N] [--quick]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
packages=(pyradiance pyviewfactor embreex numpy pyvista)

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import pyradiance, pyviewfactor, embreex, numpy, pyvista" 2>/dev/null; then
    "$venv/bin/pip" install --quiet "${packages[@]}"
fi

cd "$root"
cargo build --release -p lampyr-cli
cargo build --release -p lampyr --example export_rays --example trace_rays
"$venv/bin/python" "$here/peers.py" --root "$root" --command "$(echo "benches/peers/run.sh $*" | sed "s/ *$//")" "$@"
