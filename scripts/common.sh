# Shared by demo.sh and test.sh: install what is missing, configure and build into build/.
# Usage: source scripts/common.sh; conisim_build [extra cmake args...]
set -euo pipefail
CONISIM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CONISIM_BUILD="${CONISIM_BUILD_DIR:-$CONISIM_ROOT/build}"
CONISIM_JOBS="${CONISIM_JOBS:-2}"
# Extra CMake arguments, e.g. CONISIM_CMAKE_ARGS="-DCONISIM_WERROR=ON" (CI) or "-DCONISIM_NATIVE=ON".
read -r -a CONISIM_EXTRA_CMAKE_ARGS <<<"${CONISIM_CMAKE_ARGS:-}"

conisim_build() {
  "$CONISIM_ROOT/scripts/install-deps.sh"
  cmake -S "$CONISIM_ROOT" -B "$CONISIM_BUILD" -DCMAKE_BUILD_TYPE=Release "${CONISIM_EXTRA_CMAKE_ARGS[@]}" "$@" >&2
  cmake --build "$CONISIM_BUILD" -j "$CONISIM_JOBS" >&2
}
