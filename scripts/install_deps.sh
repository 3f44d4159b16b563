#!/usr/bin/env bash
# Installs every Debian 12 package pbvs-dekf needs. Idempotent: packages already present
# are skipped, and apt-get runs only if something is missing. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libyaml-cpp-dev libopencv-dev libvisp-dev libapriltag-dev
  liblcm-dev liblcm-bin liblcm-java default-jdk-headless
  libosmesa6-dev libgtest-dev libbenchmark-dev
  libssl-dev iproute2 util-linux python3 python3-matplotlib maven
  gstreamer1.0-plugins-base faketime
  chromium xvfb xauth
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install_deps: run as root (missing: ${missing[*]})" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install_deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
