#!/usr/bin/env bash
# Rewrites the golden graph results in tests/golden/ from the build in BUILD_DIR (default build).
# Run it only when a change of results is intended, and say why in the commit message.
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --build "${BUILD_DIR:-build}" --target update_goldens
