#!/usr/bin/env bash
# ctest Install.AnOutOfTreePluginBuildsAgainstTheInstallAndFliesBesideConiOa: what a group that
# brings its own method does, end to end (docs/extending.md):
#   1. `cmake --install` conisim into a staging prefix and check the package's files;
#   2. build examples/out_of_tree_planner against that prefix alone (find_package(conisim));
#   3. fly its APF planner (and, in one cell, its PD controller) beside coni_oa in a small paired
#      campaign on two of Table I's cells with the installed executable, then `conisim table`.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
t0=$SECONDS

cmake --install "$build" --prefix "$prefix" >"$work/install.log"
config=$(find "$prefix" -name conisimConfig.cmake)
[[ -n "$config" ]] || { echo "no conisimConfig.cmake installed" >&2; exit 1; }
for f in bin/conisim include/conisim/version.hpp include/conisim/planning/plugin_api.hpp \
         include/conisim/control/plugin_api.hpp share/conisim/scenarios/leader_following_sparse.yaml; do
  [[ -e "$prefix/$f" ]] || { echo "not installed: $f" >&2; exit 1; }
done
for f in conisimConfigVersion.cmake conisimTargets.cmake; do
  [[ -e "$(dirname "$config")/$f" ]] || { echo "not installed: $f" >&2; exit 1; }
done
find "$prefix" -name 'libconisim_planning.a' | grep -q . || { echo "no libconisim_planning.a" >&2; exit 1; }
# Installed headers include nothing from the source tree.
if grep -rn "$src" "$prefix/include" "$(dirname "$config")" >/dev/null; then
  echo "an installed file names the source tree" >&2; exit 1
fi

cmake -S "$src/examples/out_of_tree_planner" -B "$work/example" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release >"$work/example_configure.log"
cmake --build "$work/example" -j 2 >"$work/example_build.log"
lib=$work/example/libconisim_apf.so
[[ -f "$lib" ]] || { echo "the example built no $lib" >&2; exit 1; }
echo "install + example build: $((SECONDS - t0)) s"

# The Debian package: the same files under /usr, and a control file naming its dependencies.
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" >"$work/cpack.log" 2>&1) ||
  { cat "$work/cpack.log" >&2; exit 1; }
deb=$(ls "$work"/deb/conisim_*.deb)
contents=$(dpkg-deb --contents "$deb")
for f in ./usr/bin/conisim ./usr/include/conisim/planning/plugin_api.hpp conisimConfig.cmake conisimTargets.cmake \
         libconisim_planning.a; do
  grep -q -- "$f" <<<"$contents" || { echo "the .deb lacks $f" >&2; exit 1; }
done
depends=$(dpkg-deb --field "$deb" Depends)
for p in libipopt libhdf5 liboctomap libfcl libyaml-cpp libeigen3-dev coinor-libipopt-dev; do
  grep -q "$p" <<<"$depends" || { echo "the .deb's Depends lacks $p: $depends" >&2; exit 1; }
done
echo "deb: $(basename "$deb"), Depends: $depends"

# Two of Table I's cells (its seed and axis names, so its seeds), 2 paired trials each, 15 s.
cat >"$work/campaign.yaml" <<YAML
campaign:
  name: apf_install_check
  base: $prefix/share/conisim/scenarios/leader_following_sparse.yaml
  seed: 2025
  trials: 2
  set: [sim.duration_s=15]
  matrix:
    - axis: planner
      paired: true
      levels:
        coni_oa: [planner.type=coni_oa]
        apf: [planner.type=plugin, planner.plugin.library=$lib, planner.plugin.name=apf]
        apf_pd: [planner.type=plugin, planner.plugin.library=$lib, planner.plugin.name=apf,
                 uav_controller.type=plugin, uav_controller.plugin.library=$lib,
                 uav_controller.plugin.name=pd_attitude]
    - axis: task
      levels:
        leader_following: [task.type=leader_following]
    - axis: obstacles
      key: world.random_forest.pillars
      values: [150]
    - axis: speed
      levels:
        slow: [ugv.v_max_mps=0.5, ugv.omega_max_radps=0.5]
        fast: [ugv.v_max_mps=1.5, ugv.omega_max_radps=1.5]
YAML
"$prefix/bin/conisim" campaign "$work/campaign.yaml" --out "$work/c" -j 2 >"$work/campaign.log" 2>&1 ||
  { cat "$work/campaign.log" >&2; exit 1; }
"$prefix/bin/conisim" table "$work/c/campaign.h5" --format md | tee "$work/table.md"
grep -q "apf_pd" "$work/table.md" || { echo "the table has no apf_pd column" >&2; exit 1; }
# Every trial ran (none refused, none crashed).
/usr/bin/python3 - "$work/c/campaign.h5" <<'PY'
import sys
import h5py
with h5py.File(sys.argv[1], "r") as f:
    ran = f["trials/ran"][()]
    labels = [x.decode() if isinstance(x, bytes) else str(x) for x in f["enums/trial_outcome"][()]]
    outcomes = [labels[int(i)] for i in f["trials/outcome"][()]]
    assert len(ran) == 12 and all(ran), f"not every trial ran: {ran}"
    assert "crashed" not in outcomes, outcomes
print("12 trials ran")
PY
echo "total: $((SECONDS - t0)) s"
