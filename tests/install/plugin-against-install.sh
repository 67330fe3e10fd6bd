#!/usr/bin/env bash
# Installs the build tree under a fresh prefix, builds the example plugin against that install
# with its own CMakeLists, and uses it through the installed `segue`.
#   plugin-against-install.sh <build tree> <example source> <version>
# The prefix is a fresh folder outside the build tree (a program inside the build tree also
# searches the build's plugins); it is removed when every check passed.
set -euo pipefail
build=$1 example=$2 version=$3
scratch=$(mktemp -d "${TMPDIR:-/tmp}/segue-install.XXXXXX")
trap '[ $? -eq 0 ] && rm -rf "$scratch" || echo "left for inspection: $scratch" >&2' EXIT
prefix=$scratch/prefix
fail() { echo "FAILED: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" > "$scratch/install.log"
segue=$prefix/bin/segue
[ -x "$segue" ] || fail "no $segue after cmake --install"
[ -x "$prefix/bin/segue-workbench" ] || fail "no segue-workbench after cmake --install"
[ -f "$prefix/include/segue/plugin/PluginApi.h" ] || fail "the plugin API header is not installed"

# The installed program names its version and build, and finds the installed plugins (not the
# build tree's) beside itself.
"$segue" --version | tee "$scratch/version.txt"
grep -q "^Segue $version (build " "$scratch/version.txt" || fail "segue --version: $(cat "$scratch/version.txt")"
"$segue" plugins > "$scratch/plugins.txt"
grep -q "$prefix/lib/segue/plugins" "$scratch/plugins.txt" || fail "plugins not found in the prefix"
if grep -q "$build/plugins" "$scratch/plugins.txt"; then
  fail "the installed segue loaded the build tree's plugins"
fi

# The example, configured and built against the prefix only.
cmake -S "$example" -B "$scratch/example" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$scratch/configure.log" || {
  cat "$scratch/configure.log"
  fail "configuring the example against the install"
}
cmake --build "$scratch/example" > "$scratch/build.log" || {
  cat "$scratch/build.log"
  fail "building the example against the install"
}
export SEGUE_PLUGIN_PATH=$scratch/example
"$segue" plugins > "$scratch/plugins-with-example.txt"
grep -q "stick_figure" "$scratch/plugins-with-example.txt" || {
  cat "$scratch/plugins-with-example.txt"
  fail "segue plugins does not list the example"
}
if grep -q "^Not loaded" "$scratch/plugins-with-example.txt"; then
  cat "$scratch/plugins-with-example.txt"
  fail "a plugin was refused"
fi

# It opens its files: 60 frames of 7 joints, the right hand lost in one of them.
"$segue" info "$example/wave.stick" > "$scratch/info.txt"
grep -Eq "^  frames +60$" "$scratch/info.txt" || { cat "$scratch/info.txt"; fail "segue info wave.stick"; }
grep -q "(7 joints)" "$scratch/info.txt" || fail "wave.stick has 7 joints"
grep -q "59 of 60 frames fully tracked" "$scratch/info.txt" || fail "the lost hand is not tracked"
"$segue" export "$example/wave.stick" --out "$scratch/wave.bvh" > /dev/null ||
  fail "exporting the example's capture as BVH"
grep -q "^Frames: 60" "$scratch/wave.bvh" || fail "the BVH of wave.stick does not hold 60 frames"

# A broken file is refused with its file and line.
printf 'stick-figure 1\nfps 30\njoint pelvis - Pelvis\nframe 0.0 1 2\n' > "$scratch/short.stick"
if "$segue" info "$scratch/short.stick" 2> "$scratch/short.txt"; then
  fail "a frame with too few coordinates was accepted"
fi
grep -q "short.stick.*4" "$scratch/short.txt" || { cat "$scratch/short.txt"; fail "no file and line"; }
printf 'stick-figure 1\nfps 30\njoint pelvis - Pelvis\nframe 0.0 1 two 3\n' > "$scratch/word.stick"
if "$segue" info "$scratch/word.stick" 2> "$scratch/word.txt"; then
  fail "a word where a coordinate belongs was accepted"
fi
grep -q "'two' is not a number" "$scratch/word.txt" || { cat "$scratch/word.txt"; fail "no reason"; }

# Installed into the prefix's plugin folder, it loads without SEGUE_PLUGIN_PATH.
cmake --install "$scratch/example" > /dev/null
unset SEGUE_PLUGIN_PATH
"$segue" info "$example/wave.stick" | grep -Eq "^  frames +60$" ||
  fail "the example installed into Segue_PLUGIN_DIR is not loaded"
echo "ok: installed Segue $version, built and used the example plugin"
