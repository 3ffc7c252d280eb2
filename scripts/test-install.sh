#!/usr/bin/env bash
# Test the installed tree (docs/install.md): `cmake --install` of a build into
# a fresh prefix, then, against that prefix only,
#   1. examples/link/example.c built through pkg-config, shared and static;
#   2. the same program built through find_package(Scanplane), shared and
#      static (examples/link/CMakeLists.txt);
#   3. the Python package (tests/python, pytest through Debian's
#      /usr/bin/python3) with nothing but the installed tree: PYTHONPATH =
#      the installed package folder, the installed program on PATH;
#   4. the installed program: scanplane --version, and its manual page.
# usage: scripts/test-install.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=$(cd "${1:-build}" && pwd)
work="$build/install-test"
prefix="$work/prefix"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$prefix" >/dev/null
libdir=$(dirname "$(find "$prefix" -name scanplane.pc -path '*/pkgconfig/*')")
libdir=$(dirname "$libdir")
say() { echo "test-install: $*"; }
fail() { echo "test-install: FAILED: $*" >&2; exit 1; }

# One library, not one per stage.
libs=$(cd "$libdir" && ls lib*.a lib*.so* 2>/dev/null | tr '\n' ' ')
[ "$libs" = "libscanplane.a libscanplane.so libscanplane.so.0 libscanplane.so.$(
    sed -n 's/^#define SP_VERSION_STRING "\(.*\)"/\1/p' include/scanplane.h) " ] ||
  fail "expected libscanplane.{a,so} only under $libdir, found: $libs"

# 1. pkg-config.
export PKG_CONFIG_PATH="$libdir/pkgconfig"
cc=${CC:-cc}
# shellcheck disable=SC2046
$cc -std=c11 -Wall -Werror examples/link/example.c -o "$work/example-pc" \
    $(pkg-config --cflags --libs scanplane) -lm -Wl,-rpath,"$libdir"
# (ldd's output is read whole: grep -q could stop it early, failing the pipe)
loads() { local deps; deps=$(ldd "$1"); grep -q "$2" <<<"$deps"; }
loads "$work/example-pc" "$libdir/libscanplane.so.0" ||
  fail "example-pc does not load $libdir/libscanplane.so.0"
"$work/example-pc" >/dev/null || fail "example-pc"
static_libs=$(pkg-config --static --libs scanplane | sed 's/-lscanplane\b//')
# shellcheck disable=SC2086
$cc -std=c11 -Wall -Werror examples/link/example.c -o "$work/example-pc-static" \
    $(pkg-config --cflags scanplane) "$libdir/libscanplane.a" $static_libs -lm
! loads "$work/example-pc-static" libscanplane ||
  fail "example-pc-static still loads libscanplane.so"
"$work/example-pc-static" >/dev/null || fail "example-pc-static"
say "pkg-config: shared and static example programs ok"

# 2. find_package(Scanplane).
cmake -S examples/link -B "$work/cmake" -DCMAKE_PREFIX_PATH="$prefix" \
      -DREQUIRE_STATIC=ON >/dev/null
cmake --build "$work/cmake" >/dev/null
loads "$work/cmake/example" "$libdir/libscanplane.so.0" ||
  fail "find_package example does not load $libdir/libscanplane.so.0"
"$work/cmake/example" >/dev/null || fail "find_package example (shared)"
"$work/cmake/example_static" >/dev/null || fail "find_package example (static)"
say "find_package(Scanplane): shared and static example programs ok"

# 3. Python.
pydir=$(dirname "$(find "$prefix" -name __init__.py -path '*/scanplane/__init__.py')")
pydir=$(dirname "$pydir")
loaded=$(cd "$work" && env -u SCANPLANE_LIBRARY PYTHONPATH="$pydir" /usr/bin/python3 -c \
  'import scanplane, scanplane._lib as l; print(l.lib._name, scanplane.__file__)')
case "$loaded" in
  "$libdir/"*" $pydir/scanplane/__init__.py") ;;
  *) fail "the installed Python package loaded: $loaded" ;;
esac
(cd "$work" && env -u SCANPLANE_LIBRARY -u SP_CLI PYTHONPATH="$pydir" PATH="$prefix/bin:$PATH" \
   /usr/bin/python3 -m pytest -q -p no:cacheprovider "$root/tests/python") ||
  fail "pytest against the installed package"
say "Python package under $pydir ok"

# 4. The program and its manual page.
version=$("$prefix/bin/scanplane" --version)
[[ "$version" == "scanplane "* ]] || fail "scanplane --version said: $version"
man1=$(find "$prefix" -path '*/man1/scanplane.1')
[ -n "$man1" ] || fail "no man1/scanplane.1 under $prefix"
if command -v groff >/dev/null 2>&1; then
  page=$(groff -man -Tutf8 -P-c -P-b -P-u "$man1" 2>/dev/null)
  grep -q 'scanplane help VERB' <<<"$page" ||
    fail "$man1 does not format"
fi
say "installed tree under $prefix ok"
