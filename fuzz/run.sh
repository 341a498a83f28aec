#!/usr/bin/env bash
# Runs every fuzz target (or those named) for a bounded time each, seeded with the test data.
#
#   fuzz/run.sh [SECONDS] [TARGET...]      default: 180 seconds, every target
#
# Targets: obj stl ply gltf tds scene ies eulumdat. Needs a nightly toolchain and cargo-fuzz
# (`cargo install cargo-fuzz`). Each target runs with overflow checks and debug assertions on, a
# 2 GiB memory limit, a 10 s limit per input and at most 1 MiB inputs. The working corpus grows in
# fuzz/corpus/TARGET (not kept in git); an input that crashes, hangs or runs out of memory is written
# to fuzz/artifacts/TARGET/ (with libFuzzer's log, log.txt) and the script goes on with the next target, exiting non-zero at the end.
# Keep such an input under crates/lampyr/tests/data/broken/ with the error it must give
# (crates/lampyr/tests/broken_files.rs) once the reader is fixed.
set -u
cd "$(dirname "$0")"
seconds=${1:-180}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(obj stl ply gltf tds scene ies eulumdat)
data=../crates/lampyr/tests/data

# The seed files of a target: test data with its extensions, and the seeds kept here.
seeds() {
    case "$1" in
        obj) find "$data" -iname '*.obj' ;;
        stl) find "$data" -iname '*.stl' ;;
        ply) find "$data" -iname '*.ply' ;;
        gltf) find "$data" -iname '*.gltf' -o -iname '*.glb' ;;
        tds) find "$data" -iname '*.3ds' ;;
        scene) find seeds/scene "$data" -iname '*.toml' ;;
        ies) find seeds/ies "$data" -iname '*.ies' ;;
        eulumdat) find seeds/eulumdat "$data" -iname '*.ldt' ;;
        *) echo "fuzz/run.sh: unknown target '$1'" >&2; return 1 ;;
    esac
}

failed=()
for target in "${targets[@]}"; do
    mkdir -p "corpus/$target" "artifacts/$target"
    seeds "$target" | while read -r f; do cp -n "$f" "corpus/$target/" 2>/dev/null || true; done
    echo "== $target: ${seconds}s, $(ls "corpus/$target" | wc -l) inputs to start from"
    # libFuzzer's running commentary goes to artifacts/TARGET/log.txt; its summary is shown here.
    if ! cargo +nightly fuzz run --debug-assertions "$target" "corpus/$target" -- \
        -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -max_len=1048576 \
        -artifact_prefix="artifacts/$target/" -print_final_stats=1 >"artifacts/$target/log.txt" 2>&1; then
        failed+=("$target")
    fi
    grep -E '^Done|stat::number_of_executed_units|stat::peak_rss_mb|panicked at|ERROR: libFuzzer|SUMMARY|Test unit written' \
        "artifacts/$target/log.txt"
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz/run.sh: failures in: ${failed[*]} (inputs in fuzz/artifacts/)" >&2
    exit 1
fi
echo "fuzz/run.sh: no crash, hang or runaway allocation in ${targets[*]}"
