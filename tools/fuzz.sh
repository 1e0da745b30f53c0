#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz: preprocess, compile, rib) with clang, ASan
# and UBSan in build-fuzz/, and runs each for SECONDS (default 60) from seed corpora of
# the repository's shaders and scenes, with dictionaries of RSL and RIB words.
# Findings (crash-*, leak-*, timeout-*, oom-*) land in build-fuzz/findings/<target>/.
# usage: tools/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
secs="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(preprocess compile rib)

bash tools/need-clang.sh
cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSLVK_FUZZ=ON \
  -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
ninja -C build-fuzz -j2 $(printf 'fuzz_%s ' "${targets[@]}")

status=0
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t" findings="build-fuzz/findings/$t"
  mkdir -p "$corpus" "$findings"
  case "$t" in
    rib) seeds=(tests/scenes tests/scenes/bench); dict=tests/fuzz/rib.dict ;;
    *) seeds=(shaders tests/shaders); dict=tests/fuzz/rsl.dict ;;
  esac
  # Seeds small enough to mutate (the bench scenes' meshes are megabytes).
  for d in "${seeds[@]}"; do
    find "$d" -maxdepth 1 -type f -size -64k \( -name '*.sl' -o -name '*.rib' -o -name '*.h' \) \
      -exec cp -n {} "$corpus/" \;
  done
  echo "fuzz.sh: $t for ${secs}s" >&2
  # ASan's leak check is off: the compiler interns strings for the process's life. A
  # hang is an input that takes past 60 s (a mutated Blobby scene can take 18 s to read
  # under the sanitisers: a slow unit, not a hang).
  if ! ASAN_OPTIONS=detect_leaks=0 "build-fuzz/tests/fuzz/fuzz_$t" "$corpus" -dict="$dict" \
    -max_total_time="$secs" -timeout=60 -rss_limit_mb=3072 -max_len=16384 \
    -artifact_prefix="$findings/" -print_final_stats=1 2>"build-fuzz/fuzz_$t.log"; then
    status=1
    echo "fuzz.sh: $t found something: $(ls "$findings")" >&2
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|cov:" \
    "build-fuzz/fuzz_$t.log" | tail -3 >&2 || true
done
exit $status
