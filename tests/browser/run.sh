#!/usr/bin/env bash
# The report's page in a real browser: headless Chromium, driven over the DevTools pipe with the
# network cut off (cdp.py). test_viewer.py checks the 3D viewer on pages it writes itself;
# test_report.py checks the report.html of `lampyr run` and `lampyr room` (it needs the binary,
# $LAMPYR_CLI, by default target/release/lampyr, and skips itself without one).
#
# Where no Chromium is installed and this runs as root with apt-get, it installs Debian's
# chromium and poppler-utils (pdfinfo, pdftotext); otherwise it says why it skipped and exits 0.
# Arguments are passed to pytest (tests/browser/run.sh tests/browser/test_viewer.py -k drag).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"

find_browser() {
    local name
    for name in chromium chromium-browser google-chrome google-chrome-stable; do
        if command -v "$name" >/dev/null 2>&1; then
            command -v "$name"
            return 0
        fi
    done
    return 1
}

if [ -n "${LAMPYR_CHROMIUM:-}" ]; then
    browser="$LAMPYR_CHROMIUM"
elif ! browser="$(find_browser)"; then
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "browser tests: no Chromium found; installing Debian's chromium and poppler-utils"
        export DEBIAN_FRONTEND=noninteractive
        if ! { apt-get update -qq && apt-get install -y -qq --no-install-recommends chromium poppler-utils >/dev/null; }
        then
            echo "browser tests skipped: apt-get could not install chromium (see its messages above)"
            exit 0
        fi
        browser="$(find_browser)" || {
            echo "browser tests skipped: chromium was installed but is not on the PATH"
            exit 0
        }
    else
        echo "browser tests skipped: no chromium, chromium-browser or google-chrome on the PATH," \
            "and installing one needs root and apt-get"
        exit 0
    fi
fi
echo "browser tests: $("$browser" --version 2>/dev/null | head -n 1 || echo "$browser")"

python=python3
[ -x "$root/.venv/bin/python" ] && python="$root/.venv/bin/python"
if ! "$python" -c "import pytest" 2>/dev/null; then
    echo "browser tests skipped: $python has no pytest (pip install pytest)"
    exit 0
fi

export LAMPYR_CHROMIUM="$browser"
export LAMPYR_CLI="${LAMPYR_CLI:-$root/target/release/lampyr}"
# The whole folder, unless the arguments name tests of their own (a file, or file::test).
cd "$root"
paths=("$here")
for argument in "$@"; do
    [ -e "${argument%%::*}" ] && paths=()
done
exec "$python" -m pytest -p no:cacheprovider "${paths[@]}" "$@"
