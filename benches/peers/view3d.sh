#!/usr/bin/env bash
# Side-by-side view-factor matrices of a jittered closed unit cube: lampyr against NIST View3D 4.0
# (see view3d.py for what is measured).
#
# View3D is in no package registry; build it from jasondegraw/View3D by hand and give its binary
# with VIEW3D=/path/to/View3D. Without VIEW3D this script builds it into $VIEW3D_BUILD (default
# /work/view3d-build) if it is not there yet, from VIEW3D_SRC: either a source tree (with
# src/CMakeLists.txt) or a git directory of jasondegraw/View3D (a bare clone is enough, e.g.
# `git clone --bare https://github.com/jasondegraw/View3D`); the default is
# /work/.mirror/jasondegraw+View3D/repo. It builds with cmake (plain gcc -O2, no build type), or,
# without cmake, with gcc -O2 by hand; the source's commit goes to $VIEW3D_BUILD/COMMIT.
#
# This script does not build lampyr: it uses target/release/lampyr (or --lampyr PATH).
# Python: benches/peers/.venv if it has numpy, else python3 if it has numpy, else a venv with numpy
# in $VIEW3D_BUILD/venv.
#
# Usage: benches/peers/view3d.sh [--sizes 16 24] [--rounds 3] [--lampyr-args "--tolerance 1e-6" ...]
#        [--view3d-eps 1e-6 1e-4] [--out /tmp/view3d-bench] [--lampyr PATH]   (all of view3d.py's options)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${VIEW3D_BUILD:-/work/view3d-build}"
src_in="${VIEW3D_SRC:-/work/.mirror/jasondegraw+View3D/repo}"

if [ -z "${VIEW3D:-}" ]; then
    VIEW3D="$build/build/src/view3d"
    if [ ! -x "$VIEW3D" ]; then
        mkdir -p "$build"
        if [ -f "$src_in/src/CMakeLists.txt" ] || [ -f "$src_in/src/v3main.c" ]; then
            src="$src_in"
            commit="$(git -C "$src" rev-parse HEAD 2>/dev/null || echo unknown)"
        elif git --git-dir="$src_in" rev-parse HEAD >/dev/null 2>&1; then
            src="$build/src"
            rm -rf "$src" && mkdir -p "$src"
            git --git-dir="$src_in" archive HEAD | tar -x -C "$src"
            commit="$(git --git-dir="$src_in" rev-parse HEAD)"
        else
            echo "no View3D source at $src_in: set VIEW3D=/path/to/View3D or VIEW3D_SRC" >&2
            exit 1
        fi
        echo "$commit" > "$build/COMMIT"
        rm -rf "$build/build" && mkdir -p "$build/build/src"
        if command -v cmake >/dev/null; then
            cmake -S "$src" -B "$build/build" -DCMAKE_BUILD_TYPE= -DCMAKE_C_FLAGS=-O2 >"$build/build/cmake.log"
            cmake --build "$build/build" >"$build/build/make.log" 2>&1
        else
            gcc -O2 -o "$VIEW3D" "$src"/src/{ctrans,getdat,heap,misc,polygn,readvf,savevf,test3d,v3main,view3d,viewobs,viewpp,viewunob,tmpstore}.c -lm
        fi
        echo "built View3D $commit: $VIEW3D" >&2
    fi
fi
export VIEW3D

python=""
for p in "$here/.venv/bin/python" python3 "$build/venv/bin/python"; do
    if command -v "$p" >/dev/null && "$p" -c "import numpy" 2>/dev/null; then
        python="$p"
        break
    fi
done
if [ -z "$python" ]; then
    python3 -m venv "$build/venv"
    "$build/venv/bin/pip" install --quiet numpy
    python="$build/venv/bin/python"
fi

exec "$python" "$here/view3d.py" --view3d "$VIEW3D" "$@"
