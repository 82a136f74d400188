#!/usr/bin/env bash
# Builds ARGoS 3 (simulator only, no Qt/OpenGL, no docs) out of tree, installs it
# into WORK/prefix, then builds the CPFA-ARGoS and DDSA-ARGoS plugins against it.
# Nothing is written inside the source directories or the forage repository.
#
#   tools/argos/build.sh --argos-src DIR --cpfa-src DIR --ddsa-src DIR [--work DIR] [--jobs N] [--trace]
#
# --trace also builds the crowd-tracing loop functions of tools/argos/trace/
# (docs/fidelity.md, "Where the crowd diverges"; run them with tools/argos/trace.sh).
#
# Each --*-src may also be a git URL (cloned into WORK/src/NAME when the machine
# can reach it). The CPFA/DDSA sources are copied to WORK/src/NAME-patched and
# the patches in tools/argos/patches/ applied there (build-system changes only:
# current ARGoS ships no ARGoSCheckQTOpenGL module, Debian no FindLua52).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
argos_src="" cpfa_src="" ddsa_src=""
work="$HOME/argos-work"
jobs=2
trace=0
usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --argos-src) argos_src=$2; shift 2 ;;
    --cpfa-src) cpfa_src=$2; shift 2 ;;
    --ddsa-src) ddsa_src=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --trace) trace=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "build.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
for pair in "argos-src:$argos_src" "cpfa-src:$cpfa_src" "ddsa-src:$ddsa_src"; do
  if [ -z "${pair#*:}" ]; then echo "build.sh: --${pair%%:*} DIR is required" >&2; exit 2; fi
done
mkdir -p "$work/src"
work=$(cd "$work" && pwd)
prefix=$work/prefix

# A directory, or a git URL cloned once into WORK/src/NAME.
source_dir() {
  local given=$1 name=$2
  if [ -d "$given" ]; then (cd "$given" && pwd); return; fi
  case "$given" in
    http*://*|git@*|*.git)
      if [ ! -d "$work/src/$name/.git" ]; then git clone --quiet "$given" "$work/src/$name" >&2; fi
      echo "$work/src/$name" ;;
    *) echo "build.sh: '$given' is neither a directory nor a git URL" >&2; exit 2 ;;
  esac
}
argos_src=$(source_dir "$argos_src" argos3)
cpfa_src=$(source_dir "$cpfa_src" CPFA-ARGoS)
ddsa_src=$(source_dir "$ddsa_src" DDSA-ARGoS)
[ -f "$argos_src/src/CMakeLists.txt" ] || { echo "build.sh: $argos_src/src/CMakeLists.txt not found (not an ARGoS 3 source tree)" >&2; exit 2; }
# ARGoS's headers are included as <argos3/...> through the symbolic link
# src/argos3 -> . ; a snapshot extracted file by file turns it into a plain file
# and the build fails much later (argos3/core/utility/math/general.h: No such file).
if [ ! -L "$argos_src/src/argos3" ]; then
  echo "build.sh: $argos_src/src/argos3 is not a symbolic link to '.' (an ARGoS tree extracted file by file?)." >&2
  echo "  Extract the snapshot whole, keeping links: git --git-dir=REPO archive HEAD -- . ':(exclude)PATH-OF-A-MISSING-BLOB' | tar -x -C DIR" >&2
  exit 2
fi
[ -f "$cpfa_src/source/CPFA/CPFA_controller.cpp" ] || { echo "build.sh: $cpfa_src is not a CPFA-ARGoS tree" >&2; exit 2; }
[ -f "$ddsa_src/source/DSA/DSA_controller.cpp" ] || { echo "build.sh: $ddsa_src is not a DDSA-ARGoS tree" >&2; exit 2; }

# Debian build dependencies of the ARGoS simulator (only what is missing).
packages="build-essential cmake pkg-config git patch libfreeimage-dev libfreeimageplus-dev liblua5.3-dev"
missing=""
for p in $packages; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends $missing
fi

# ARGoS: simulator, no Qt/OpenGL, no docs. Only what the foot-bot CPFA/DDSA
# experiments load is built (core, entities, media, generic robot, foot-bot,
# dynamics2d and pointmass3d, which the foot-bot links): two thirds of ARGoS's
# sources (the builderbot, drone, pi-puck, ... and dynamics3d/Bullet) are skipped.
argos_targets="argos3 argos3core_simulator argos3plugin_simulator_entities argos3plugin_simulator_media
  argos3plugin_simulator_genericrobot argos3plugin_simulator_dynamics2d argos3plugin_simulator_pointmass3d
  argos3plugin_simulator_footbot"
# Installed directory by directory: the parents only their own files, the built ones whole.
argos_parent_dirs=". plugins plugins/simulator plugins/simulator/physics_engines plugins/robots"
argos_built_dirs="core plugins/simulator/entities plugins/simulator/media plugins/simulator/physics_engines/dynamics2d
  plugins/simulator/physics_engines/pointmass3d plugins/robots/generic plugins/robots/foot-bot"
# Written only after a complete build and install: a build that failed or was
# cut is started again from scratch, never reused.
argos_stamp=$prefix/.forage-argos-built
if [ ! -f "$argos_stamp" ] || [ "$(cat "$argos_stamp")" != "$argos_src" ]; then
  rm -rf "$work/build/argos3" "$prefix"
  mkdir -p "$work/build/argos3"
  cd "$work/build/argos3"
  nice -n 10 cmake "$argos_src/src" \
    -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$prefix" \
    -DARGOS_BUILD_FOR=simulator \
    -DARGOS_FORCE_NO_QTOPENGL=ON \
    -DARGOS_DOCUMENTATION=OFF \
    -DARGOS_INSTALL_LDSOCONF=OFF \
    -DARGOS_BUILD_NATIVE=OFF
  # shellcheck disable=SC2086
  nice -n 10 make -j"$jobs" $argos_targets
  for dir in $argos_parent_dirs; do cmake -DCMAKE_INSTALL_LOCAL_ONLY=ON -P "$dir/cmake_install.cmake" >/dev/null; done
  for dir in $argos_built_dirs; do cmake -P "$dir/cmake_install.cmake" >/dev/null; done
  [ -x "$prefix/bin/argos3" ] || { echo "build.sh: the ARGoS install left no $prefix/bin/argos3" >&2; exit 1; }
  echo "$argos_src" > "$argos_stamp"
  cd - >/dev/null
fi
export LD_LIBRARY_PATH="$prefix/lib/argos3${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"

# A plugin: fresh copy of its source, the harness patch applied, built out of tree.
build_plugin() {
  local name=$1 src=$2 patch_file=$3
  local copy=$work/src/$name-patched
  rm -rf "$copy"; mkdir -p "$copy"
  (cd "$src" && tar --exclude=./build --exclude=.git -cf - .) | tar -xf - -C "$copy"
  patch -d "$copy" -p1 --quiet < "$patch_file"
  mkdir -p "$work/build/$name"
  (cd "$work/build/$name" &&
   nice -n 10 cmake "$copy" -DCMAKE_BUILD_TYPE=Release -DBUILD_EVOLVER=NO \
     -DCMAKE_PREFIX_PATH="$prefix" -DARGoS_DIR="$prefix/share/argos3/cmake" \
     -DARGOS_CMAKE_DIR="$prefix/share/argos3/cmake" >/dev/null &&
   nice -n 10 make -j"$jobs")
}
build_plugin CPFA-ARGoS "$cpfa_src" "$here/patches/cpfa-argos.patch"
build_plugin DDSA-ARGoS "$ddsa_src" "$here/patches/ddsa-argos.patch"

# The crowd tracers: each plugin's loop functions plus a line per robot per tick.
build_tracer() {  # NAME SOURCE PLUGIN-SOURCE-DIR PLUGIN-BUILD-DIR LOOP-LIBRARY CONTROLLER-LIBRARY
  nice -n 10 g++ -O2 -std=c++17 -shared -fPIC -o "$work/build/trace/lib$1.so" "$here/trace/$2" \
    -I"$prefix/include" -I/usr/include/lua5.3 -I"$work/src/$3" -L"$work/build/$4" -l"$5" -l"$6" \
    -L"$prefix/lib/argos3" -largos3core_simulator -largos3plugin_simulator_footbot \
    -largos3plugin_simulator_entities -largos3plugin_simulator_genericrobot
}
if [ "$trace" = 1 ]; then
  mkdir -p "$work/build/trace"
  build_tracer forage_crowd_trace cpfa_crowd_trace.cpp CPFA-ARGoS-patched CPFA-ARGoS/source/CPFA \
    CPFA_loop_functions CPFA_controller
  build_tracer forage_ddsa_trace ddsa_crowd_trace.cpp DDSA-ARGoS-patched DDSA-ARGoS/source/DSA \
    DSA_loop_functions DSA_controller
fi

# What run_cells.py needs to know.
cat > "$work/env.sh" <<ENV
# Written by tools/argos/build.sh: source before running argos3.
export PATH="$prefix/bin:\$PATH"
export LD_LIBRARY_PATH="$prefix/lib/argos3:$work/build/CPFA-ARGoS/source/CPFA:$work/build/CPFA-ARGoS/source/Base:$work/build/DDSA-ARGoS/source/DSA:$work/build/DDSA-ARGoS/source/Base\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
export ARGOS_PLUGIN_PATH="$prefix/lib/argos3"
export FORAGE_ARGOS_CPFA_LIB="$work/build/CPFA-ARGoS/source/CPFA"
export FORAGE_ARGOS_DDSA_LIB="$work/build/DDSA-ARGoS/source/DSA"
export FORAGE_ARGOS_TRACE_LIB="$work/build/trace"
ENV
echo "Built: $prefix/bin/argos3; plugins in $work/build/{CPFA-ARGoS,DDSA-ARGoS}; environment: $work/env.sh"
