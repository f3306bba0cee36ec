#!/usr/bin/env bash
# Fetches, on a machine with the package registries, what tools/gpu_bench needs on a GPU machine that
# has Python, numpy, scipy and safetensors but no network: the pinned wgpu wheel and its cffi for
# Python 3.11-3.13 into .device/wheels, and the Vulkan loader packages into .gl (both git-ignored;
# a device run carries them). Usage: bash tools/gpu_bench/fetch_device_deps.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
rm -rf .device/wheels
mkdir -p .device/wheels .gl /tmp/amd64/partial
# numpy (rendercanvas's one dependency) is already there; the rest, pinned, without dependencies.
for py in 3.11 3.12 3.13; do
  python3 -m pip download -q --no-deps --only-binary=:all: --python-version "$py" \
    --platform manylinux_2_28_x86_64 --platform manylinux2014_x86_64 -d .device/wheels \
    wgpu==0.32.0 rendercanvas==2.7.2 cffi==2.1.1 pycparser==3.12
done
o='-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64'
# shellcheck disable=SC2086
apt-get $o update -qq
# shellcheck disable=SC2086
(cd .gl && apt-get $o download -qq libvulkan1)
du -sh .device .gl
