#!/usr/bin/env bash
# Build the core with ThreadSanitizer and run the C++ mesher self-test, whose two-thread case
# (Mesh3DOptions::threads = 2: the input's intersection check on a second thread) must show no
# data race. Usage: bash .ci/tsan.sh [BUILD_DIR]   (from the repository root)
set -euo pipefail
build=${1:-build-tsan}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCREMESH_PYTHON=OFF \
  -DINCREMESH_CPP_TESTS=ON -DCMAKE_CXX_FLAGS="-fsanitize=thread" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread"
cmake --build "$build" -j 2 --target test_mesh3d_selfcheck
TSAN_OPTIONS=halt_on_error=1 "$build/test_mesh3d_selfcheck"
