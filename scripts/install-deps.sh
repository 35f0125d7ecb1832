#!/usr/bin/env bash
# Installs the Debian 12 packages thicket needs. Idempotent; silent when all are present.
# --fuzz: also clang and libFuzzer, for `make fuzz`.
# --cluster: also Slurm and GNU parallel, for the tests of experiments in shards (`make test`
#   asks for them; 9 packages, about 30 s with apt-get update here). Debian enables the
#   slurmctld, slurmd and munge services it installs; without /etc/slurm/slurm.conf the two
#   Slurm ones do not start, and the tests run daemons of their own on free ports.
# --ros: also Debian's ROS 1 (Noetic-era packages of bookworm), for ros/ (thicket_flight_node,
#   thicket fly --ros/--bag) and its tests (`make test` asks for them; 177 packages, about
#   70 s here). The build finds them through their CMake configs; without them ros/ is skipped.
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libopencv-dev libpng-dev libjpeg-dev libtiff-dev libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib
  dpkg-dev file
)
for flag in "$@"; do
  case "$flag" in
    --fuzz) packages+=(clang-14 libfuzzer-14-dev) ;;
    --cluster) packages+=(slurm-wlm parallel) ;;
    --ros) packages+=(ros-core-dev libcv-bridge-dev libimage-transport-dev libtf2-ros-dev
                      libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
                      libvisualization-msgs-dev libdiagnostic-msgs-dev librosbag-dev
                      libtopic-tools-dev python3-rostest python3-catkin-pkg
                      python3-ament-package) ;;
    *) echo "install-deps: unknown flag $flag (--fuzz, --cluster, --ros)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
