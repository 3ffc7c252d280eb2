#!/usr/bin/env bash
# Fuzz scanplane's readers with libFuzzer (clang-14, ASan + UBSan); see
# docs/robustness.md "Fuzzing".
#
#   scripts/fuzz.sh TARGET [SECONDS [libFuzzer flags...]]   one campaign
#   scripts/fuzz.sh --smoke [SECONDS]                        every target briefly (CI)
#
# TARGET: points display scene mesh npy.  The harness runs niced, one process,
# seeded by fuzz/corpus/TARGET with fuzz/dict/TARGET.dict; what it learns goes
# to fuzz-work/TARGET/corpus (never into the repository's seeds), crashes to
# fuzz-work/TARGET/artifacts/.  Exit status non-zero on a finding.
# Environment: SP_FUZZ_BUILD (build folder, default build-fuzz), SP_FUZZ_WORK
# (default fuzz-work), CC (default clang-14).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${SP_FUZZ_BUILD:-build-fuzz}
W=${SP_FUZZ_WORK:-fuzz-work}
TARGETS="points display scene mesh npy"

build() {
  CC=${CC:-clang-14} cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=Debug -DSP_FUZZ=ON >/dev/null
  cmake --build "$B" -j "$(nproc 2>/dev/null || echo 2)" --target "$@" >/dev/null
}

# run TARGET SECONDS [flags...]
run() {
  local t=$1 secs=$2
  shift 2
  mkdir -p "$W/$t/corpus" "$W/$t/artifacts"
  # -malloc_limit_mb: libFuzzer's own malloc limit would also fire inside the
  # guarded worker (a fork of the harness), which has limits of its own
  nice -n 10 "$B/fuzz_$t" -max_total_time="$secs" -timeout=60 -rss_limit_mb=4096 \
    -malloc_limit_mb=1048576 -dict="fuzz/dict/$t.dict" -artifact_prefix="$W/$t/artifacts/" \
    -print_final_stats=1 "$@" "$W/$t/corpus" "fuzz/corpus/$t"
}

if [ "${1:-}" = "--smoke" ]; then
  secs=${2:-5}
  build $(for t in $TARGETS; do printf 'fuzz_%s ' "$t"; done)
  for t in $TARGETS; do
    echo "fuzz smoke: $t (${secs} s)" >&2
    run "$t" "$secs" 2>&1 | grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)' >&2
  done
  exit 0
fi
t=${1:?usage: scripts/fuzz.sh TARGET [SECONDS [flags...]] | --smoke [SECONDS]}
case " $TARGETS " in *" $t "*) ;; *) echo "unknown target '$t' ($TARGETS)" >&2; exit 2;; esac
secs=${2:-3600}
shift $(( $# >= 2 ? 2 : 1 ))
build "fuzz_$t"
run "$t" "$secs" "$@"
