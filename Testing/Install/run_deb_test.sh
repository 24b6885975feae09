#!/bin/sh
# The Debian package: cpack -G DEB; its metadata and files; dpkg -i; registered in
# /usr/bin/paraview.conf; the real ParaView GUI lists and auto-loads it (check_gui_plugin.py);
# pvpython finds it by name with nothing given (Docs/examples/installed_plugin.py); the
# downstream C++ example finds the package under /usr with nothing given; dpkg -r removes
# every file and the registration. Needs root or password-less sudo; ctest runs it alone
# (RUN_SERIAL), because an installed plugin auto-loads into every ParaView process.
#   run_deb_test.sh <build dir> <source dir> <version> <plugin dir relative to /usr>
set -eu
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
version=$3
plugins=/usr/$4
package=paraview-plugin-metropolis-sampling
conf=/usr/bin/paraview.conf
list=$plugins/MetropolisSampling.plugins.xml
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo -n true 2>/dev/null || {
    echo "FAILED: installing a .deb needs root or password-less sudo" >&2
    exit 1
  }
  sudo="sudo -n"
fi
scratch=$(mktemp -d "${TMPDIR:-/tmp}/metropolis-deb.XXXXXX")
chmod 755 "$scratch"
cleanup() {
  if dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    $sudo dpkg -r "$package" > /dev/null 2>&1 || true
  fi
  rm -rf "$scratch"
}
trap cleanup EXIT
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
# A run stopped half-way may have left the package installed.
if dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
  echo "removing a $package left installed"
  $sudo dpkg -r "$package" > /dev/null
fi
had_conf=no
[ -f "$conf" ] && had_conf=yes

echo "== cpack -G DEB"
(cd "$scratch" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/cpack") \
  > "$scratch/cpack.log" 2>&1 || {
  cat "$scratch/cpack.log"
  fail "cpack"
}
deb=$(ls "$scratch"/cpack/*.deb)
echo "$deb"
dpkg-deb -f "$deb" Package Version Architecture Depends
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "package version is not $version"
dpkg-deb -c "$deb" | awk '{print $6}' > "$scratch/contents"
for file in "$plugins/MetropolisSampling/MetropolisSampling.so" \
  "$plugins/MetropolisSampling/libMetropolisSamplingFilters.so" \
  "$plugins/MetropolisSampling/libMetropolisSamplingRepresentations.so" "$list"; do
  grep -qx "\.$file" "$scratch/contents" || fail "the package lacks $file"
done

echo "== dpkg -i"
$sudo dpkg -i "$deb" || fail "dpkg -i"
grep -qxF "$list" "$conf" || fail "$conf does not name $list"
cat "$conf"

echo "== the real GUI lists and auto-loads it"
mkdir -p "$scratch/gui"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$scratch}"
METROPOLIS_DEB_OUTPUT="$scratch/gui" METROPOLIS_VERSION="$version" \
  METROPOLIS_PLUGIN_FILE="$plugins/MetropolisSampling/MetropolisSampling.so" \
  timeout 180 xvfb-run -a -n $((100 + $$ % 800)) -s "-screen 0 1280x1024x24" \
  paraview --dr --script="$source/Testing/Install/check_gui_plugin.py" \
  > "$scratch/gui/paraview.log" 2>&1 || true
cat "$scratch/gui/RESULT" 2>/dev/null || { tail -n 30 "$scratch/gui/paraview.log"; fail "no RESULT"; }
[ "$(tail -n 1 "$scratch/gui/RESULT")" = passed ] || fail "the GUI check"

echo "== pvpython finds it by name"
OMP_NUM_THREADS=2 pvpython --force-offscreen-rendering "$source/Docs/examples/installed_plugin.py" \
  --output "$scratch/python" --version "$version" --expect-registered \
  --expect-file "$plugins/MetropolisSampling/MetropolisSampling.so" 2>&1 | tee "$scratch/python.log"
[ "$(tail -n 1 "$scratch/python.log")" = passed ] || fail "pvpython by name"

echo "== the C++ example finds the package under /usr"
env -u CMAKE_PREFIX_PATH -u MetropolisSampling_DIR cmake -S "$source/Docs/examples/cxx" \
  -B "$scratch/cxx" > "$scratch/cxx.log" 2>&1 || { cat "$scratch/cxx.log"; fail "configure"; }
grep '^MetropolisSampling_DIR:' "$scratch/cxx/CMakeCache.txt"
cmake --build "$scratch/cxx" > "$scratch/cxx-build.log" 2>&1 || {
  cat "$scratch/cxx-build.log"
  fail "build"
}
"$scratch/cxx/sample_to_image" --version
OMP_NUM_THREADS=2 "$scratch/cxx/sample_to_image" "$scratch/cxx/xray.vti" 100000 32 ||
  fail "the C++ example against /usr"

echo "== dpkg -r"
$sudo dpkg -r "$package" || fail "dpkg -r"
while read -r file; do
  file=${file#.}
  if [ -f "$file" ]; then
    fail "$file is left after dpkg -r"
  fi
done < "$scratch/contents"
[ ! -d "$plugins/MetropolisSampling" ] || fail "$plugins/MetropolisSampling is left"
if [ -f "$conf" ] && grep -qxF "$list" "$conf"; then
  fail "$conf still names $list"
fi
if [ $had_conf = no ] && [ -f "$conf" ]; then
  fail "$conf is left"
fi
pvpython -c "
from paraview import servermanager as sm
info = sm.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
names = [info.GetPluginName(i) for i in range(info.GetNumberOfPlugins())]
assert 'MetropolisSampling' not in names, names
print('pvpython no longer lists it:', names)" || fail "still listed after dpkg -r"
echo passed
