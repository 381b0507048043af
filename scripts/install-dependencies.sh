#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine lacks to build, run and test
# cotransport: Debian packages (as root, or through sudo) and the web
# viewer's npm packages (from web/package-lock.json). Slurm and munge are
# for the tests only: the Slurm test starts a cluster of this one machine.
# pybind11 builds the Python module (docs/python.md); matplotlib, nbconvert
# and ipykernel run its example notebook.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git
  libbullet-dev libeigen3-dev nlohmann-json3-dev libgtest-dev
  libopencv-dev libfreetype-dev fonts-dejavu-core ffmpeg libavformat-dev libavcodec-dev libavutil-dev
  gstreamer1.0-plugins-ugly gstreamer1.0-plugins-good
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  chromium clang-format
  hyperfine
  slurmctld slurmd slurm-client munge
  python3-dev pybind11-dev python3-numpy python3-pandas python3-matplotlib
  jupyter-nbconvert python3-ipykernel
)
command -v node >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The viewer's libraries (three.js, uPlot, esbuild; playwright-core for the
# browser tests), exactly as locked.
npm ci --prefix web --no-audit --no-fund
