#!/usr/bin/env bash
# Build the core with AddressSanitizer + UndefinedBehaviorSanitizer and run
#  1. the C++ self-test (ctest), and
#  2. the pytest subset marked `sanitizer_subset` against the sanitized extension module.
# Usage: bash .ci/sanitizer.sh [BUILD_DIR]   (from the repository root)
set -euo pipefail
build=${1:-build-asan}
py=${PYTHON:-python3}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DINCREMESH_SANITIZE=ON \
  -DINCREMESH_PYTHON=ON -DINCREMESH_CPP_TESTS=ON \
  -Dpybind11_DIR="$($py -m pybind11 --cmakedir)" -DPython_EXECUTABLE="$(command -v "$py")"
cmake --build "$build" -j 2
(cd "$build" && ctest --output-on-failure)

pkg="$(cd "$build" && pwd)/pkg"  # absolute: compared with the module path below
rm -rf "$pkg" && mkdir -p "$pkg"
cp -r src_cpp/python/incremesh "$pkg/"
rm -f "$pkg"/incremesh/_core*.so
cp "$build"/_core*.so "$pkg/incremesh/"
preload="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)"
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Make sure the sanitized module is the one imported.
LD_PRELOAD="$preload" PYTHONPATH="$pkg:$PWD" $py -c "
import incremesh._core as c, sys
assert c.__file__.startswith('$pkg'), c.__file__
print('sanitized module:', c.__file__)"
LD_PRELOAD="$preload" PYTHONPATH="$pkg:$PWD" $py -m pytest -q -m sanitizer_subset -p no:cacheprovider tests
