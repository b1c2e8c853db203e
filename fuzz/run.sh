#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each of them.
#
#   fuzz/run.sh [SECONDS]      run every fuzz_* target for SECONDS (default 30) each
#
# Every CMake target named fuzz_* in the tree is built and run (add one with
# talus_add_fuzzer() from fuzz/CMakeLists.txt, or any add_executable linked with
# -fsanitize=fuzzer). For a target fuzz_NAME, optional files:
#   fuzz/seeds/NAME/*        seed inputs, copied into the corpus
#   fuzz/seeds/NAME.globs    file-name patterns (one per line, e.g. *.json); matching repository
#                            files under 1 MiB are copied into the corpus as seeds
#   fuzz/seeds/NAME.dict     a libFuzzer dictionary
# The corpus grows in build-fuzz/corpus/fuzz_NAME across runs; a crash leaves its input in
# build-fuzz/artifacts/ and makes this script exit 1.
# Environment: TALUS_FUZZ_BUILD (build folder, default build-fuzz), TALUS_FUZZ_SOURCE (CMake
# source folder, default the repository), JOBS (build jobs, default 2).
set -euo pipefail

seconds=${1:-30}
case "$seconds" in '' | *[!0-9]*) echo "usage: $0 [SECONDS]" >&2; exit 64 ;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TALUS_FUZZ_BUILD:-$root/build-fuzz}
source_dir=${TALUS_FUZZ_SOURCE:-$root}
jobs=${JOBS:-2}
mkdir -p "$build"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g"

cmake -S "$source_dir" -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Release -DTALUS_FUZZ=ON -DTALUS_BUILD_TESTS=OFF \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; echo "fuzz: configure failed" >&2; exit 1; }

# every target called fuzz_* (Makefile generators list "... NAME", Ninja "NAME: phony")
mapfile -t targets < <(cmake --build "$build" --target help |
  sed -nE 's/^(\.\.\. )?(fuzz_[A-Za-z0-9_]+)(:.*)?$/\2/p' | sort -u)
if [ ${#targets[@]} -eq 0 ]; then echo "fuzz: no fuzz_* targets found" >&2; exit 1; fi
echo "fuzz: building ${targets[*]}"
cmake --build "$build" -j"$jobs" --target "${targets[@]}"

failed=()
summary=()
for t in "${targets[@]}"; do
  bin=$(find "$build" -type f -name "$t" -perm -u+x -not -path '*/CMakeFiles/*' | head -n 1)
  if [ -z "$bin" ]; then echo "fuzz: $t built but not found" >&2; failed+=("$t"); continue; fi
  name=${t#fuzz_}
  corpus=$build/corpus/$t
  artifacts=$build/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  # seeds: checked-in ones, then repository files matching the target's patterns
  if [ -d "$root/fuzz/seeds/$name" ]; then cp -n "$root/fuzz/seeds/$name"/* "$corpus"/ 2>/dev/null || true; fi
  if [ -f "$root/fuzz/seeds/$name.globs" ]; then
    while IFS= read -r pattern; do
      [ -z "$pattern" ] && continue
      find "$root" \( -path "$root/.git" -o -path "$root/build*" \) -prune -o \
        -type f -name "$pattern" -size -1024k -print0 |
        while IFS= read -r -d '' f; do
          cp -n "$f" "$corpus/seed-$(sha256sum "$f" | cut -c1-16)-$(basename "$f")"
        done
    done <"$root/fuzz/seeds/$name.globs"
  fi
  args=(-max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048
        -max_len=65536 -artifact_prefix="$artifacts/")
  [ -f "$root/fuzz/seeds/$name.dict" ] && args+=(-dict="$root/fuzz/seeds/$name.dict")
  log=$build/$t.log
  echo "fuzz: $t for ${seconds}s (corpus $corpus: $(find "$corpus" -type f | wc -l) inputs)"
  set +e
  "$bin" "${args[@]}" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -n 1 || true)
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n 1 || true)
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' "$log" | tail -n 1 || true)
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    tail -n 40 "$log" >&2
    summary+=("$t: FAILED (exit $rc), see $log and $artifacts/")
  else
    summary+=("$t: ok, ${execs:-?} runs, ${rate:-?} execs/s, coverage ${cov:-?} edges")
  fi
done

printf 'fuzz: %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then echo "fuzz: failures in ${failed[*]}" >&2; exit 1; fi
