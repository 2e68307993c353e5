#!/usr/bin/env bash
# The test command: installs what the tests need where it can, then runs `cargo test --release`.
#
#   As root (a fresh Debian or Ubuntu machine, CI): the Debian packages below.
#   Always: a Python virtual environment target/venv with vtk (reads the ParaView output back),
#   snakemake and its Slurm executor plugin (the sweep workflow's tests), pinned.
#
# A test whose tool is still missing fails and says how to install it. Arguments go to cargo test.
set -euo pipefail
cd "$(dirname "$0")/.."
export DEBIAN_FRONTEND=noninteractive

packages=(
    # Mesa's CPU rasterisers for egui_kittest snapshots and the explorer under Xvfb
    mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri
    libx11-6 libx11-xcb1 libxcursor1 libxi6 libxkbcommon-x11-0
    # the real-window screenshot test
    xvfb xauth imagemagick x11-apps
    # the virtual environment
    python3-venv python3-pip
    # the single-node Slurm the workflow's test starts (scripts/slurm_local.sh)
    slurm-wlm munge
)
if [[ $(id -u) == 0 ]] && command -v apt-get >/dev/null; then
    echo "test.sh: installing Debian packages: ${packages[*]}"
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
else
    echo "test.sh: not root (or no apt-get): skipping the Debian packages; the tests that need them" \
        "say what to install (${packages[*]})"
fi

venv=target/venv
if [[ ! -x $venv/bin/snakemake ]] || ! "$venv/bin/python" -c 'import vtkmodules' 2>/dev/null; then
    echo "test.sh: Python packages into $venv"
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check \
        vtk==9.7.2 snakemake==9.27.1 snakemake-executor-plugin-slurm==2.8.0
fi
export PATH="$PWD/$venv/bin:$PATH"

# egui_kittest and the explorer render through wgpu on Mesa's Vulkan driver.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
export WGPU_BACKEND="${WGPU_BACKEND:-vulkan}"
exec cargo test --release "$@"
