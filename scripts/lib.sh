# Shared by scripts/demo, scripts/test and scripts/bench: install what is missing,
# configure and build both trees. Source it; it defines functions only.

HEXVOLUME_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
HEXVOLUME_BUILD=${HEXVOLUME_BUILD_DIR:-$HEXVOLUME_ROOT/build}

# The Debian 12 packages, as checked on a clean minimal system
# (scripts/check-fresh proves the list on a clean Debian 12 root), plus matplotlib for
# the benchmark's plots.
HEXVOLUME_PACKAGES=(
  build-essential cmake ninja-build python3-dev
  paraview paraview-dev python3-paraview
  qtbase5-dev qttools5-dev libqt5svg5-dev libqt5x11extras5-dev libqt5opengl5-dev
  qtxmlpatterns5-dev-tools
  libhdf5-openmpi-dev libutfcpp-dev libtheora-dev libavformat-dev libswscale-dev
  libgl2ps-dev libgdal-dev libglew-dev libdouble-conversion-dev libfreetype-dev
  libcgal-dev libgmp-dev libmpfr-dev libglm-dev libtet1.5-dev
  xvfb xauth libgl1-mesa-dri
  python3-matplotlib
)

hexvolume_log() { printf '== %s\n' "$*"; }

# Install the packages that are missing (sudo only when not root).
hexvolume_install_packages() {
  local missing=() p
  for p in "${HEXVOLUME_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    hexvolume_log "packages: all ${#HEXVOLUME_PACKAGES[@]} installed"
    return 0
  fi
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  hexvolume_log "packages: installing ${#missing[@]} missing: ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# Configure (first time only) and build build/vtk and build/paraview with Ninja.
hexvolume_build() {
  local flags=(
    -G Ninja
    -DCMAKE_BUILD_TYPE=Release
    -DPython3_EXECUTABLE=/usr/bin/python3
    -DHDF5_PREFER_PARALLEL=ON
    -DHEXVOLUME_ENV_DIR="$HEXVOLUME_BUILD"
  )
  local start=$SECONDS
  if [ ! -f "$HEXVOLUME_BUILD/vtk/build.ninja" ]; then
    hexvolume_log "configure build/vtk"
    cmake -S "$HEXVOLUME_ROOT" -B "$HEXVOLUME_BUILD/vtk" "${flags[@]}" "$@" \
      -DVTK_DIR=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk
  fi
  if [ ! -f "$HEXVOLUME_BUILD/paraview/build.ninja" ]; then
    hexvolume_log "configure build/paraview"
    cmake -S "$HEXVOLUME_ROOT" -B "$HEXVOLUME_BUILD/paraview" "${flags[@]}" "$@" \
      -DHEXVOLUME_BUILD_PARAVIEW_PLUGIN=ON -DParaView_DIR=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11
  fi
  hexvolume_log "build build/vtk"
  cmake --build "$HEXVOLUME_BUILD/vtk"
  hexvolume_log "build build/paraview"
  cmake --build "$HEXVOLUME_BUILD/paraview"
  # One ctest run over both trees, with one summary.
  printf 'subdirs("vtk" "paraview")\n' > "$HEXVOLUME_BUILD/CTestTestfile.cmake"
  hexvolume_log "build done in $((SECONDS - start)) s"
}

# Configure (first time only) and build build/sanitize: the VTK tree with
# AddressSanitizer and UndefinedBehaviorSanitizer (scripts/test --sanitize).
hexvolume_build_sanitized() {
  local dir="$HEXVOLUME_BUILD/sanitize"
  local sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  if [ ! -f "$dir/build.ninja" ]; then
    hexvolume_log "configure build/sanitize"
    cmake -S "$HEXVOLUME_ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DPython3_EXECUTABLE=/usr/bin/python3 -DHDF5_PREFER_PARALLEL=ON -DHEXVOLUME_ENV_DIR="$dir" \
      -DCMAKE_C_FLAGS="$sanitize" -DCMAKE_CXX_FLAGS="$sanitize" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DVTK_DIR=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk
  fi
  hexvolume_log "build build/sanitize"
  cmake --build "$dir"
}

# Run a command with a private Xvfb server (Mesa llvmpipe renders there), so that
# tests see the same X visual on every machine. -noreset: by default the server resets
# each time its last client leaves, and a client connecting meanwhile is refused (VTK
# 9.2's window then aborts the process); the tests start and end hundreds of clients
# (600 short-lived connections two at a time: 3 refused with resets, none without).
hexvolume_with_display() {
  xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" "$@"
}
