#!/usr/bin/env bash
# Installs the Debian 12 packages thicket needs. Idempotent; silent when all are present.
# --fuzz: also clang and libFuzzer, for `make fuzz`.
# --cluster: also Slurm and GNU parallel, for the tests of experiments in shards (`make test`
#   asks for them; 9 packages, about 30 s with apt-get update here). Debian enables the
#   slurmctld, slurmd and munge services it installs; without /etc/slurm/slurm.conf the two
#   Slurm ones do not start, and the tests run daemons of their own on free ports.
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libopencv-dev libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib
)
for flag in "$@"; do
  case "$flag" in
    --fuzz) packages+=(clang-14 libfuzzer-14-dev) ;;
    --cluster) packages+=(slurm-wlm parallel) ;;
    *) echo "install-deps: unknown flag $flag (--fuzz, --cluster)" >&2; exit 2 ;;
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
