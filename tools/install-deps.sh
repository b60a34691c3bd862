#!/bin/sh
# Installs every Debian 12 package Atoll needs to build, test and render (run as root).
set -eu
export DEBIAN_FRONTEND=noninteractive
apt-get update
# clang's libFuzzer runtime (libclang-rt-14-dev) is only a recommendation of clang, so it is named.
apt-get install -y --no-install-recommends \
  build-essential cmake ninja-build pkg-config python3-glad \
  libglm-dev libglfw3-dev libboost-filesystem-dev libopenimageio-dev \
  libtinygltf-dev libdraco-dev libmeshoptimizer-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev libimgui-dev \
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri \
  xvfb xauth libx11-dev gnuplot-nox graphviz clang clang-format libclang-rt-14-dev
