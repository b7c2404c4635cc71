#!/usr/bin/env bash
# One-command setup on Debian 12: installs the apt packages, finds (or fetches) YADE's headers at the installed version,
# builds, and installs the plugin and the Python package where plain `yade` and `yade-batch` load them.
# Re-running upgrades in place. Usage:
#   sudo ./setup.sh                    # system install (root)
#   ./setup.sh --overlay DIR           # non-root: a YADE_PREFIX overlay in DIR (apt packages must already be installed)
#   options: --build-dir DIR (default ./build)  --no-install (build only)  --jobs N
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build_dir="$here/build"
overlay=""
install=1
jobs=$(nproc)
src_dir=${YADE_SOURCE_DIR:-/usr/local/src/yade-2023.02a}

die() { echo "setup.sh: $*" >&2; exit 1; }

while [ $# -gt 0 ]; do
  case "$1" in
    --overlay) overlay=$(realpath -m "${2:?--overlay needs a folder}"); shift 2 ;;
    --build-dir) build_dir=$(realpath -m "${2:?--build-dir needs a folder}"); shift 2 ;;
    --no-install) install=0; shift ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done

# The Boost development packages of the version yade's library was built with (1.74 on Debian 12, 1.83 on Ubuntu 24.04).
if ! apt-cache show libyade > /dev/null 2>&1 && [ "$(id -u)" -eq 0 ]; then apt-get update -qq; fi
boost=$(apt-cache depends libyade 2>/dev/null | sed -n 's/.*libboost-[a-z-]*\([0-9][0-9]*\.[0-9][0-9]*\)\.0$/\1/p' | head -n 1)
boost=${boost:-1.74}
packages=(yade cmake g++ make git binutils libeigen3-dev python3-dev libopenmpi-dev libgtest-dev
  python3-vtk9  # VTK's own reader checks the VTK output (checkScenarioVtk)
  qtbase5-dev freeglut3-dev libglu1-mesa-dev  # the GUI renderer (Gl1_Superellipsoid), built only when they are present
  xvfb xauth  # headless snapshots (scripts/render.py) and the GUI checks
  openmpi-bin python3-mpi4py  # yade.mpy runs (tests/mpi)
  ccache)  # a re-run, or a build of another checkout of the same sources, recompiles nothing that is unchanged
for component in python serialization log system thread filesystem iostreams regex date-time chrono atomic; do
  packages+=("libboost-$component$boost-dev")
done
missing=()
for p in "${packages[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  [ "$(id -u)" -eq 0 ] || die "missing Debian packages (install them as root): ${missing[*]}"
  echo "== installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" python3-numpy python3-matplotlib
fi

# Where the installed yade lives, from its launcher (Debian: yade -> yade-double) and the Python on its first line.
launcher=$(readlink -f "$(command -v yade)") || die "no yade launcher on PATH"
yade_python=$(head -n 1 "$launcher" | sed 's/^#! *//; s/ .*//')
multiarch=$("$yade_python" -c "import sysconfig; print(sysconfig.get_config_var('MULTIARCH'))") || die "cannot run yade's Python $yade_python"
yade_lib="$(dirname "$(dirname "$launcher")")/lib/$multiarch/$(basename "$launcher")"
site_dir=$("$yade_python" -c "import site; print(site.getsitepackages()[0])")

version=$(HOME=${HOME:-/tmp} "$yade_python" -c "import sys; sys.path.insert(0, '$yade_lib/py/yade'); import config; print(config.version)") \
  || die "cannot read the installed yade's version from $yade_lib/py/yade/config.py"

if [ ! -f "$src_dir/core/Shape.hpp" ]; then
  echo "== YADE $version headers not in $src_dir: fetching them with git"
  git clone --quiet --depth 1 --branch "$version" https://gitlab.com/yade-dev/trunk.git "$src_dir" \
    || die "could not get YADE $version's source into $src_dir. Get it there yourself (any git copy of YADE: git --git-dir=DIR archive $version | tar -x -C $src_dir) or set YADE_SOURCE_DIR."
fi

echo "== configuring and building in $build_dir"
mkdir -p "$build_dir"
compiler_launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
# Paths relative to the checkout in ccache's keys: every checkout shares the cache.
if command -v ccache > /dev/null; then compiler_launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); export CCACHE_BASEDIR="$here"; fi
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DYADE_SOURCE_DIR="$src_dir" "${compiler_launcher[@]}" > "$build_dir/configure.log" 2>&1 \
  || { cat "$build_dir/configure.log" >&2; die "configure failed (log above)"; }
cmake --build "$build_dir" -j "$jobs"

[ "$install" -eq 1 ] || { echo "== built (not installed)"; exit 0; }

if [ -z "$overlay" ]; then
  [ "$(id -u)" -eq 0 ] || die "a system install needs root; as a user, run: ./setup.sh --overlay ~/yade-overlay"
  # yade loads every libsuperellipsoid.so under its library folder: remove old copies so that only the new one remains.
  find "$yade_lib" -name 'libsuperellipsoid*.so*' -not -path "$yade_lib/py/*" -delete
  rm -rf "$site_dir/superellipsoid"
  # Files of the previous install from this build folder (e.g. check scripts since renamed) go too.
  [ -f "$build_dir/install_manifest.txt" ] && xargs -r rm -f < "$build_dir/install_manifest.txt"
  cmake --install "$build_dir" > /dev/null
  echo "== installed: $(find "$yade_lib" -name 'libsuperellipsoid*.so' | tr '\n' ' ')and $site_dir/superellipsoid"
  echo "   try: yade -n -x $here/scripts/packing.py"
else
  lib="$overlay/lib/$multiarch/$(basename "$launcher")"
  mkdir -p "$lib/superellipsoid" "$overlay/python"
  ln -sfn "$yade_lib/py" "$lib/py"
  rm -f "$lib/superellipsoid/"libsuperellipsoid*.so*
  cp "$build_dir/libsuperellipsoid.so" "$lib/superellipsoid/"
  # The GUI renderer, when it was built, beside the core library it links ($ORIGIN).
  [ -f "$build_dir/libsuperellipsoid_gl.so" ] && cp "$build_dir/libsuperellipsoid_gl.so" "$lib/superellipsoid/"
  rm -rf "$overlay/python/superellipsoid"
  cp -r "$here/py/superellipsoid" "$overlay/python/"
  echo "== overlay ready in $overlay; use it with:"
  echo "   export YADE_PREFIX=$overlay PYTHONPATH=$overlay/python"
fi
