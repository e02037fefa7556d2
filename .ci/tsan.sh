#!/usr/bin/env bash
# Build the core with ThreadSanitizer and run the C++ mesher self-test, whose two-thread case
# (Mesh3DOptions::threads = 2: the input's intersection check and the small-angle
# classification on a second thread, beside the insertion of the input points) must show no
# data race. Usage: bash .ci/tsan.sh [BUILD_DIR]   (from the repository root)
set -euo pipefail
build=${1:-build-tsan}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DINCREMESH_PYTHON=OFF \
  -DINCREMESH_CPP_TESTS=ON -DCMAKE_CXX_FLAGS="-fsanitize=thread" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread"
cmake --build "$build" -j 2 --target test_mesh3d_selfcheck
# Some kernels randomise mmap too widely for this ThreadSanitizer runtime ("unexpected memory
# mapping"): then the test runs again with address randomisation off.
log="$build/tsan.log"
if ! TSAN_OPTIONS=halt_on_error=1 "$build/test_mesh3d_selfcheck" > "$log" 2>&1; then
  if grep -q "unexpected memory mapping" "$log"; then
    TSAN_OPTIONS=halt_on_error=1 setarch "$(uname -m)" -R "$build/test_mesh3d_selfcheck"
    exit $?
  fi
  cat "$log"
  exit 1
fi
cat "$log"
