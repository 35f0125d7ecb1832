#!/usr/bin/env bash
# The installed package, as a user meets it: cmake --install into a fresh prefix, the thicket
# command and its default configuration from there, an outside project built with
# find_package(thicket) that flies, and the Debian packages of cpack with their contents.
# Usage: run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install test: $*" >&2; exit 1; }

install_log=$(cmake --install "$build" --prefix "$tmp/prefix")
p=$tmp/prefix
# Everything lands under the prefix; no ROS workspace files (setup.sh, .catkin) anywhere.
outside=$(printf '%s\n' "$install_log" | grep -E '^-- (Installing|Up-to-date):' |
          grep -v -F -- "$p/" || true)
[ -z "$outside" ] || fail "cmake --install wrote outside the prefix: $outside"
for f in setup.sh env.sh .catkin _setup_util.py; do
  [ ! -e "$p/$f" ] || fail "cmake --install put a ROS workspace file $f under the prefix"
done
for f in bin/thicket include/thicket/stack/flight_stack.h lib/libthicket_stack.a \
         lib/cmake/thicket/thicketConfig.cmake lib/cmake/thicket/thicketConfigVersion.cmake \
         lib/cmake/thicket/thicketTargets.cmake share/thicket/config/stack.yml \
         share/thicket/config/experiments/smoke.yml share/thicket/scripts/plot_experiment.py; do
  [ -e "$p/$f" ] || fail "cmake --install put no $f under the prefix"
done
# The installed command reads its installed configuration.
for y in "$p"/share/thicket/config/*.yml; do
  "$p/bin/thicket" --config "$y" config dump >/dev/null || fail "thicket --config $y failed"
done

# An outside project: find_package(thicket), link thicket::sim, fly.
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$p" >/dev/null || fail "the consumer project does not configure"
cmake --build "$tmp/consumer" -j2 >/dev/null || fail "the consumer project does not build"
"$tmp/consumer/consumer" || fail "the consumer's flight did not arrive"
"$tmp/consumer/own_vehicle" "$src/tests/install/consumer/vehicle.yml" \
  || fail "own_vehicle (the stack alone, docs/library.md) did not fly past its poles"

# cpack: thicket (the command) and thicket-dev (headers, libraries, CMake package).
(cd "$tmp" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/deb" >"$tmp/cpack.log" 2>&1) \
  || { cat "$tmp/cpack.log" >&2; fail "cpack -G DEB failed"; }
run_deb=$(ls "$tmp"/deb/thicket_*.deb)
dev_deb=$(ls "$tmp"/deb/thicket-dev_*.deb)
run_files=$(dpkg-deb -c "$run_deb")
dev_files=$(dpkg-deb -c "$dev_deb")
has() { [[ "$1" == *"$2"* ]]; }
has "$run_files" ' ./usr/bin/thicket' || fail "$run_deb has no /usr/bin/thicket"
has "$run_files" ' ./usr/share/thicket/config/perception.yml' \
  || fail "$run_deb has no default configuration"
has "$dev_files" ' ./usr/lib/cmake/thicket/thicketConfig.cmake' \
  || fail "$dev_deb has no thicketConfig.cmake"
has "$dev_files" ' ./usr/include/thicket/perception/depth_model.h' || fail "$dev_deb has no headers"
depends=$(dpkg-deb -f "$run_deb" Depends)
for lib in libopencv-imgproc libyaml-cpp libc6; do
  has "$depends" "$lib" || fail "$run_deb does not declare $lib (Depends: $depends)"
done
has "$(dpkg-deb -f "$dev_deb" Depends)" libopencv-dev \
  || fail "$dev_deb does not declare libopencv-dev"
echo "install test: prefix, outside project, $(basename "$run_deb") and $(basename "$dev_deb") ok"
