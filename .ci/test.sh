#!/usr/bin/env bash
# Install incremesh with its test, harness and comparator extras, then run the test suite.
# This is the README's test command (`bash .ci/test.sh`).
set -euo pipefail
cd "$(dirname "$0")/.."
py=${PYTHON:-python3}
$py -m pip install -q ".[test,harness,compare]"
# two workers: the suite is CPU-bound and CI has 2 cores
$py -m pytest -q -p no:cacheprovider -n 2 tests
