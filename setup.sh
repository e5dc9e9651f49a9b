#!/usr/bin/env bash
# Installs, from Debian's archive, whatever pancake needs to build and test that is missing.
# Idempotent: when every package is present it only checks (well under a second) and exits.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libtomlplusplus-dev libcli11-dev libpng-dev
  libosmesa6-dev libegl-dev libegl-mesa0 libgl-dev libgl1-mesa-dri
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  libplplot-dev plplot-driver-cairo
  libgtest-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
