#!/usr/bin/env bash
# Installs the Debian packages conisim builds, tests and plots with. Idempotent: packages already
# present are skipped, so a second run costs one dpkg query. Needs root or sudo for apt-get.
set -euo pipefail

build_pkgs=(
  build-essential cmake pkg-config git
  libeigen3-dev libfcl-dev libccd-dev liboctomap-dev coinor-libipopt-dev
  libyaml-cpp-dev libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev liblbfgs-dev
  zlib1g-dev
  # MCAP recordings' chunk compression (conisim export, docs/visualisation.md).
  libzstd-dev
  # The conisim Python module and planner.type python (docs/python.md): pybind11 and Debian's
  # Python headers; pytest runs its tests.
  pybind11-dev python3-dev python3-pytest
  # Optimised BLAS for MUMPS' dense fronts (the condensed NMPC's KKT is dense): Debian's
  # alternatives make it libblas.so.3 on install; serial, so no threads compete with campaigns.
  # Measured: 2.0 -> 1.2 ms median per NMPC solve (docs/mpc.md).
  libopenblas0-serial
  # The executable's malloc (CONISIM_ALLOCATOR): Ipopt allocates and frees ~3,000 small blocks per
  # NMPC solve; jemalloc does that in ~8 % fewer instructions of the whole solve (docs/mpc.md).
  libjemalloc-dev
  # The style check (ctest Style.CodeFollowsClangFormat; .clang-format names clang-format 14).
  clang-format-14
)
# ffmpeg: scripts/render_trial.py's MP4 encoder and the test's ffprobe.
plot_pkgs=(python3 python3-numpy python3-h5py python3-matplotlib ffmpeg)

# scripts/sanitize.sh: clang with its sanitizer and libFuzzer runtimes, llvm-symbolizer for stacks,
# lld to link the instrumented executables.
clang_pkgs=(clang-14 libclang-rt-14-dev llvm-14 lld-14)

want=("${build_pkgs[@]}")
if [[ "${CONISIM_SKIP_PLOT_DEPS:-0}" != 1 ]]; then want+=("${plot_pkgs[@]}"); fi
if [[ "${CONISIM_WITH_CLANG:-0}" == 1 ]]; then want+=("${clang_pkgs[@]}"); fi

missing=()
for p in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then exit 0; fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
