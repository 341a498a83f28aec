#!/usr/bin/env bash
# Cross-check of lampyr's IES (LM-63-2019) and EULUMDAT writers with luxpy's reader.
# Makes a virtualenv in tests/photometry/.venv, writes the files with the write_photometry example
# into a temporary folder, and checks them with check_luxpy.py (exit status 1 on any mismatch).
#
# luxpy 1.12 imports matplotlib without declaring it, and fails to import with NumPy 2.3 or later
# (float() of a one-element array in luxpy.spectrum), hence the two extra requirements.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"

[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check luxpy "numpy<2.3" matplotlib

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
(cd "$root" && cargo run --release --quiet --example write_photometry -- "$out" >/dev/null)
"$venv/bin/python" "$here/check_luxpy.py" "$out"
