#!/usr/bin/env bash
# Fuzzes the YAML readers, the checkpoint reader, the replay reader, the finished-trials reader
# (compare --resume) and the readers of the study's records (reproduce) with libFuzzer (clang from
# Debian, ASan + UBSan) for SECONDS per target (default 60). The corpus starts
# from params/*.yaml and fuzz/corpus/; it grows in build-fuzz/corpus/ between
# runs. A crash, hang or sanitizer report fails the script and is kept in
# build-fuzz/crashes/TARGET/: copy it into fuzz/regressions/TARGET/, fix the
# reader, and the ordinary suite (tests/fuzz_regression_test.cpp) replays it
# from then on.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}

packages=(clang libclang-rt-14-dev ninja-build cmake pkg-config libeigen3-dev libyaml-cpp-dev libfmt-dev
          libcairo2-dev libxxhash-dev nlohmann-json3-dev)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "forage fuzz: installing ${missing[*]}"
  sudo_prefix=""
  [[ $(id -u) -ne 0 ]] && sudo_prefix="sudo"
  $sudo_prefix apt-get -o DPkg::Lock::Timeout=600 update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_prefix apt-get -o DPkg::Lock::Timeout=600 install -y -qq \
    --no-install-recommends "${missing[@]}"
fi

build=${FORAGE_FUZZ_BUILD_DIR:-build-fuzz}
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFORAGE_FUZZ=ON > /dev/null
cmake --build "$build" -j "$(nproc)"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# libFuzzer times a unit by the wall clock, so a clock step (a fresh machine
# syncing its time) or a stalled machine can make a millisecond unit look
# slow. A slow unit is run again on its own: still slow past the timeout, it
# stays a failure; quick this time, it is set aside with a note.
recheck_slow_units() {
  local target=$1 crashes=$2 unit
  for unit in "$crashes"/slow-unit-*; do
    [[ -e $unit ]] || continue
    local started=$EPOCHREALTIME
    if timeout 10 "$build/fuzz/${target}_fuzzer" "$unit" > /dev/null 2>&1; then
      local seconds_again
      seconds_again=$(awk -v from="$started" -v to="$EPOCHREALTIME" 'BEGIN { printf "%.2f", to - from }')
      mkdir -p "$build/slow/$target"
      mv "$unit" "$build/slow/$target/"
      echo "forage fuzz: $(basename "$unit") ran in $seconds_again s when run again on its own (the first" \
           "timing was a clock step or a stalled machine), not a hang; kept in $build/slow/$target/"
    fi
  done
}

status=0
for target in yaml_inputs checkpoint replay finished_trials study_records; do
  corpus="$build/corpus/$target"
  crashes="$build/crashes/$target"
  mkdir -p "$corpus" "$crashes"
  if [[ $target == yaml_inputs ]]; then cp params/*.yaml "$corpus/"; else cp fuzz/corpus/"$target"/* "$corpus/"; fi
  cp fuzz/regressions/"$target"/* "$corpus/" 2>/dev/null || true
  echo "=== fuzzing $target for $seconds s ==="
  if ! "$build/fuzz/${target}_fuzzer" -max_total_time="$seconds" -timeout=10 -report_slow_units=10 -rss_limit_mb=2048 -max_len=16384 \
       -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" 2>&1 | tail -n 25; then
    status=1
  fi
  recheck_slow_units "$target" "$crashes"
  if compgen -G "$crashes/*" > /dev/null; then
    echo "forage fuzz: $target found inputs that crash, hang or trip a sanitizer: $(ls "$crashes")"
    status=1
  fi
done
exit $status
