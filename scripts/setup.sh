#!/usr/bin/env bash
# Installs the Debian 12 packages voxcap needs, if any is missing. Idempotent; says what it does.
# Optional packages (headless Chromium for the report tests, three.js for the report's 3D view)
# are tried; if they cannot be installed, setup goes on, the tests that need them skip with a
# message and reports say why they have no 3D view.
set -euo pipefail

PACKAGES=(
  cmake g++ make pkg-config
  libpcl-dev libopencv-dev libeigen3-dev libflann-dev libboost-dev
  catch2 libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev libtbb-dev
)
OPTIONAL=(chromium libjs-three)

missingOf() {
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then echo "$p"; fi
  done
}
mapfile -t missing < <(missingOf "${PACKAGES[@]}")
mapfile -t optional < <(missingOf "${OPTIONAL[@]}")

if ((${#missing[@]} == 0 && ${#optional[@]} == 0)); then
  echo "[setup] all $((${#PACKAGES[@]} + ${#OPTIONAL[@]})) packages are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq || echo "[setup] apt-get update failed; trying with the package lists there are"
if ((${#missing[@]} > 0)); then
  echo "[setup] installing: ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ((${#optional[@]} > 0)); then
  echo "[setup] installing (optional): ${optional[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${optional[@]}" ||
    echo "[setup] warning: could not install ${optional[*]}; the tests that need it will skip"
fi
echo "[setup] done"
