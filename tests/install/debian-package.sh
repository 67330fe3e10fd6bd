#!/usr/bin/env bash
# Makes the Debian package from the build tree (cpack), checks its metadata and contents, and
# runs the programs from the unpacked files (the layout is relative: bin/../lib/segue/plugins).
#   debian-package.sh <build tree> <version>
set -euo pipefail
build=$1 version=$2
scratch=$(mktemp -d "${TMPDIR:-/tmp}/segue-deb.XXXXXX")
trap '[ $? -eq 0 ] && rm -rf "$scratch" || echo "left for inspection: $scratch" >&2' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

(cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -B "$scratch" > cpack.log) || {
  cat "$scratch/cpack.log"
  fail "cpack"
}
deb=$(ls "$scratch"/segue_"$version"_*.deb 2> /dev/null | head -1)
[ -n "$deb" ] || fail "no segue_${version}_<arch>.deb in $scratch"
dpkg-deb --info "$deb" > "$scratch/info.txt"
cat "$scratch/info.txt"
grep -q "^ Package: segue$" "$scratch/info.txt" || fail "package name"
grep -q "^ Version: $version$" "$scratch/info.txt" || fail "package version"
# The libraries the programs and plugins link, as dpkg-shlibdeps found them.
for dependency in libqt5widgets5 'libvtk9' 'libpcl-io' libopenni2-0 libpng16-16 libzip4; do
  grep "^ Depends:" "$scratch/info.txt" | grep -q "$dependency" || fail "Depends lacks $dependency"
done

dpkg-deb --contents "$deb" > "$scratch/contents.txt"
for file in ./usr/bin/segue ./usr/bin/segue-workbench ./usr/lib/segue/plugins/segue_bvh.so \
  ./usr/include/segue/plugin/PluginApi.h ./usr/lib/cmake/Segue/SegueConfig.cmake \
  ./usr/share/segue/sample_sessions/greetings/recipe.json; do
  grep -q " $file$" "$scratch/contents.txt" || fail "the package lacks $file"
done
grep -q "OpenNI2/Drivers/libSegueVirtualCamera.so.0$" "$scratch/contents.txt" ||
  fail "the package lacks the virtual camera driver"

dpkg-deb --extract "$deb" "$scratch/root"
segue=$scratch/root/usr/bin/segue
"$segue" --version | grep -q "^Segue $version" || fail "segue --version from the package"
"$segue" plugins > "$scratch/plugins.txt"
grep -q "$scratch/root/usr/lib/segue/plugins" "$scratch/plugins.txt" ||
  fail "the unpacked segue does not find its plugins"
for plugin in kinect_skeletons depth_images point_clouds bvh numpy openni2; do
  grep -q "$plugin" "$scratch/plugins.txt" || fail "plugin $plugin missing from the package"
done
echo "ok: $(basename "$deb"), $(du -h "$deb" | cut -f1)"
