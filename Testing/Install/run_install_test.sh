#!/bin/sh
# The installed package, used as another team would use it, with no path into the build
# tree: cmake --install into a scratch prefix; only public headers there, none of the
# plain-C++ core's; no installed CMake file or run path naming the build or source tree;
# the downstream C++ example (Docs/examples/cxx) configured with CMAKE_PREFIX_PATH=<prefix>
# alone, built, run (--version, then its pipeline and checks); the pvpython example
# loading the installed plugin by name from the prefix's plugin folder; the package's
# MetropolisSampling_PLUGIN_DIRECTORY, as find_package gives it, naming the prefix's own
# plugin folder, both for this build and for one configured with the prefix /usr/local
# (where the library folder is lib, not lib/<multiarch>), built and installed here.
#   run_install_test.sh <build dir> <source dir> <version> <plugin dir relative to prefix>
set -eu
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
version=$3
plugins=$4
scratch=$(mktemp -d "${TMPDIR:-/tmp}/metropolis-install.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
prefix=$scratch/prefix
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
# check_package <prefix> <plugin folder relative to it>: find_package(MetropolisSampling)
# with CMAKE_PREFIX_PATH=<prefix> alone gives this version and, as the plugin folder, the
# prefix's own, which holds the plugin.
check_package() {
  probe=$scratch/probe-$(basename "$1")
  env -u MetropolisSampling_DIR cmake -S "$source/Testing/Install/package_probe" -B "$probe" \
    -DCMAKE_PREFIX_PATH="$1" > "$probe.log" 2>&1 || {
    cat "$probe.log"
    fail "find_package(MetropolisSampling) from $1"
  }
  cat "$probe/package.txt"
  grep -qx "version=$version" "$probe/package.txt" || fail "the package's version is not $version"
  grep -qxF "plugin_directory=$1/$2" "$probe/package.txt" ||
    fail "MetropolisSampling_PLUGIN_DIRECTORY is not $1/$2"
  test -f "$1/$2/MetropolisSampling/MetropolisSampling.so" ||
    fail "no MetropolisSampling/ in MetropolisSampling_PLUGIN_DIRECTORY"
}

echo "== cmake --install $build --prefix $prefix"
cmake --install "$build" --prefix "$prefix" > "$scratch/install.log" || {
  cat "$scratch/install.log"
  fail "cmake --install"
}
(cd "$prefix" && find . -type f -o -type l | sort) > "$scratch/files"
cat "$scratch/files"

echo "== the plugin where ParaView keeps plugins, with its plugin list"
test -f "$prefix/$plugins/MetropolisSampling/MetropolisSampling.so" || fail "no plugin in $plugins"
test -f "$prefix/$plugins/MetropolisSampling/libMetropolisSamplingFilters.so" ||
  fail "no module library beside the plugin"
grep -q '<Plugin name="MetropolisSampling" auto_load="1"/>' \
  "$prefix/$plugins/MetropolisSampling.plugins.xml" || fail "plugin list without auto-load"

echo "== only public headers"
headers=$(grep '^\./include/' "$scratch/files" | sed 's|.*/||' | sort | tr '\n' ' ')
expected="MetropolisSamplingFiltersModule.h MetropolisSamplingRepresentationsModule.h MetropolisSamplingVersion.h MetropolisSampling_paraview_plugins.h vtkInformationMetropolisMetaDataKey.h vtkMetropolisImageRepresentation.h vtkMetropolisPointSampler.h vtkParticleImageAccumulator.h vtkTornadoSource.h "
[ "$headers" = "$expected" ] || fail "headers: $headers; expected: $expected"
for private in "$source"/Filters/Core/*.h "$source"/Filters/Metropolis[A-Z]*.h; do
  name=$(basename "$private")
  if grep -q "/$name\$" "$scratch/files"; then
    fail "private header $name installed"
  fi
done

echo "== no installed CMake file or run path names the build or source tree"
if grep -rlF -e "$build" -e "$source" --include='*.cmake' --include='*.xml' "$prefix"; then
  fail "installed files above name $build or $source"
fi
for library in $(grep '\.so$' "$scratch/files"); do
  runpath=$(readelf -d "$prefix/$library" | sed -n 's/.*R\(UN\)\{0,1\}PATH.*\[\(.*\)\]/\2/p')
  case "$runpath" in
    *"$build"* | *"$source"*) fail "$library's run path $runpath names the build tree" ;;
  esac
  echo "$library: run path ${runpath:-none}"
done

echo "== the package's variables from the prefix"
check_package "$prefix" "$plugins"

echo "== the downstream C++ example against the prefix only"
env -u MetropolisSampling_DIR cmake -S "$source/Docs/examples/cxx" -B "$scratch/cxx" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$scratch/cxx.log" 2>&1 || {
  cat "$scratch/cxx.log"
  fail "configuring the C++ example"
}
grep '^MetropolisSampling_DIR:' "$scratch/cxx/CMakeCache.txt"
grep -q "^MetropolisSampling_DIR:PATH=$prefix/" "$scratch/cxx/CMakeCache.txt" ||
  fail "the package was not found in the prefix"
cmake --build "$scratch/cxx" > "$scratch/cxx-build.log" 2>&1 || {
  cat "$scratch/cxx-build.log"
  fail "building the C++ example"
}
ldd "$scratch/cxx/sample_to_image" | grep MetropolisSampling
ldd "$scratch/cxx/sample_to_image" | grep -q "libMetropolisSamplingFilters.so => $prefix/" ||
  fail "the example does not run with the prefix's library"
"$scratch/cxx/sample_to_image" --version | tee "$scratch/version"
grep -qx "sample_to_image (MetropolisSampling) $version, library $version" "$scratch/version" ||
  fail "version is not $version"
OMP_NUM_THREADS=2 "$scratch/cxx/sample_to_image" "$scratch/cxx/xray.vti" 200000 64 ||
  fail "the C++ example's pipeline"

echo "== the pvpython example: the installed plugin by name"
# (--plugin-search-paths takes a list: the option after it ends the list)
OMP_NUM_THREADS=2 pvpython --plugin-search-paths="$prefix/$plugins/MetropolisSampling" \
  --force-offscreen-rendering "$source/Docs/examples/installed_plugin.py" \
  --output "$scratch/python" --version "$version" \
  --expect-file "$prefix/$plugins/MetropolisSampling/MetropolisSampling.so" 2>&1 |
  tee "$scratch/python.log"
[ "$(tail -n 1 "$scratch/python.log")" = passed ] || fail "the pvpython example"

echo "== configured for /usr/local: built, installed into a scratch prefix, found there"
# Unoptimised (CMAKE_BUILD_TYPE None), to build faster: only its package is looked at.
local_build=$scratch/local-build
local_prefix=$scratch/local
cmake -S "$source" -B "$local_build" -DCMAKE_INSTALL_PREFIX=/usr/local -DCMAKE_BUILD_TYPE=None \
  -DBUILD_TESTING=OFF -DMETROPOLIS_BUILD_BENCHMARKS=OFF > "$scratch/local.log" 2>&1 &&
  cmake --build "$local_build" -j 2 >> "$scratch/local.log" 2>&1 &&
  cmake --install "$local_build" --prefix "$local_prefix" >> "$scratch/local.log" 2>&1 || {
  tail -n 30 "$scratch/local.log"
  fail "configuring, building or installing with the prefix /usr/local"
}
local_libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$local_build/CMakeCache.txt")
local_plugins=$local_libdir/paraview-${plugins#*/paraview-}
echo "library folder $local_libdir, plugins in $local_plugins"
check_package "$local_prefix" "$local_plugins"
echo passed
