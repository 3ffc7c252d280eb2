#!/usr/bin/env bash
# Fuzz scanplane's readers with libFuzzer (clang-14, ASan + UBSan); see
# docs/robustness.md "Fuzzing".
#
#   scripts/fuzz.sh TARGET [SECONDS [libFuzzer flags...]]   one campaign
#   scripts/fuzz.sh --smoke [SECONDS]                        every target briefly (CI;
#                                     3 s each; skipped with a message without clang-14)
#
# TARGET: points display scene mesh cloud npy.  The harness runs niced, one process,
# seeded by fuzz/corpus/TARGET with fuzz/dict/TARGET.dict; what it learns goes
# to fuzz-work/TARGET/corpus (never into the repository's seeds), crashes to
# fuzz-work/TARGET/artifacts/.  Exit status non-zero on a finding.
# Environment: SP_FUZZ_BUILD (build folder, default build-fuzz), SP_FUZZ_WORK
# (default fuzz-work), CC (default clang-14), ASAN_OPTIONS (default below),
# SP_FUZZ_NICE (default 19), LSAN_OPTIONS (default none: every leak is a
# finding, libfyaml's too).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${SP_FUZZ_BUILD:-build-fuzz}
W=${SP_FUZZ_WORK:-fuzz-work}
TARGETS="points display scene mesh cloud npy"

build() {
  CC=${CC:-clang-14} cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Debug -DSP_FUZZ=ON >/dev/null
  cmake --build "$B" -j "$(nproc 2>/dev/null || echo 2)" --target "$@" >/dev/null
}

# The malformed-input corpus (tests/malformed, docs/robustness.md) seeds the
# readers that take its files as they are (the mesh harness wants a first
# byte that picks the extension).
extra_seeds() {
  case $1 in
    points) echo tests/malformed/points ;;
    display) echo tests/malformed/display ;;
    scene) echo tests/malformed/scene ;;
    npy) echo tests/malformed/npy ;;
  esac
}

# run TARGET SECONDS [flags...]; new inputs go to $CORPUS (default
# $W/TARGET/corpus)
run() {
  local t=$1 secs=$2
  shift 2
  local corpus=${CORPUS:-$W/$t/corpus}
  mkdir -p "$corpus" "$W/$t/artifacts"
  # -malloc_limit_mb: libFuzzer's own malloc limit would also fire inside the
  # guarded worker (a fork of the harness), which has limits of its own
  # the harnesses' scratch folders (fuzz_common.h) go under one folder of
  # this run, removed when it ends however the fuzzer ends
  local base=${SP_FUZZ_TMP:-/dev/shm} scratch rc=0
  [ -w "$base" ] || base=${TMPDIR:-/tmp}
  scratch=$(mktemp -d "$base/scanplane-fuzz-run.XXXXXX")
  # ASan's quarantine (freed memory held back to catch late uses) at 16 MiB
  # instead of 256: the harnesses' inputs are small, and a process whose
  # allocations cycle through 256 MiB writes to that many distinct pages;
  # after each fork of a new guarded worker (one per crash of a library)
  # every such page is copied on its first write, in both processes: half
  # the executions of the display harness (docs/robustness.md "Fuzzing")
  LSAN_OPTIONS=${LSAN_OPTIONS:-} ASAN_OPTIONS=${ASAN_OPTIONS:-quarantine_size_mb=16} SP_FUZZ_TMP=$scratch nice -n "${SP_FUZZ_NICE:-19}" "$B/fuzz_$t" -max_total_time="$secs" -timeout=60 \
    -rss_limit_mb=4096 -malloc_limit_mb=1048576 -dict="fuzz/dict/$t.dict" \
    -artifact_prefix="$W/$t/artifacts/" -print_final_stats=1 "$@" "$corpus" \
    "fuzz/corpus/$t" $(extra_seeds "$t") || rc=$?
  rm -rf "$scratch"
  return $rc
}

# Can clang-14 link a libFuzzer program here (clang-14 and libclang-rt-14-dev)?
can_fuzz() {
  command -v "${CC:-clang-14}" >/dev/null 2>&1 || return 1
  local probe
  probe=$(mktemp -d)
  printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n)\n{ (void)d; (void)n; return 0; }\n' >"$probe/p.c"
  "${CC:-clang-14}" -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" >/dev/null 2>&1
  local rc=$?
  rm -rf "$probe"
  return $rc
}

if [ "${1:-}" = "--smoke" ]; then
  secs=${2:-3}
  if ! can_fuzz; then
    echo "fuzz smoke skipped: ${CC:-clang-14} cannot build libFuzzer programs here (scripts/install-deps.sh installs clang-14 and libclang-rt-14-dev)" >&2
    exit 0
  fi
  build $(for t in $TARGETS; do printf 'fuzz_%s ' "$t"; done)
  mkdir -p "$W"
  for t in $TARGETS; do
    log="$W/smoke-$t.log"
    # from the seeds alone, into a corpus thrown away: the same work each time
    rm -rf "$W/smoke-corpus"
    if CORPUS="$W/smoke-corpus" run "$t" "$secs" >"$log" 2>&1; then
      echo "fuzz smoke: $t: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') executions in $secs s, no finding" >&2
    else
      echo "fuzz smoke: $t: FINDING (log $log, the input under $W/$t/artifacts/):" >&2
      tail -n 60 "$log" >&2
      exit 1
    fi
  done
  rm -rf "$W/smoke-corpus"
  exit 0
fi
t=${1:?usage: scripts/fuzz.sh TARGET [SECONDS [flags...]] | --smoke [SECONDS]}
case " $TARGETS " in *" $t "*) ;; *) echo "unknown target '$t' ($TARGETS)" >&2; exit 2;; esac
secs=${2:-3600}
shift $(( $# >= 2 ? 2 : 1 ))
build "fuzz_$t"
run "$t" "$secs" "$@"
