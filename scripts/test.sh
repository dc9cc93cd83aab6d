#!/usr/bin/env bash
# Builds conisim (Release, into build/) and runs the whole test suite with ctest.
# Idempotent; installs missing Debian packages first (needs root or sudo).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
conisim_build -DBUILD_TESTING=ON
# The independent readers the export tests read MCAP files with (tests/node/package-lock.json).
conisim_node_readers
cd "$CONISIM_BUILD"
ctest --output-on-failure -j "$CONISIM_JOBS" --timeout 600
