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

# npm packages the tests read conisim's exports with (tests/node): installed from the lock file when
# missing or older than it. Needs node and npm (Debian's nodejs and npm packages, or the machine's).
conisim_node_readers() {
  local dir="$CONISIM_ROOT/tests/node"
  if [[ -f "$dir/node_modules/.package-lock.json" && "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]]; then
    return 0
  fi
  if ! command -v npm >/dev/null; then
    echo "conisim: npm is missing; installing Debian's nodejs and npm for tests/node" >&2
    local sudo_cmd=()
    [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends nodejs npm >&2
  fi
  npm ci --prefix "$dir" --no-audit --no-fund --loglevel=error >&2
}
