#!/usr/bin/env bash
# Installed like any Linux tool: `cmake --install` into a fresh prefix, then the
# installed binary renders the installed default scene from another folder, reading
# its shaders and textures from PREFIX/share/terramarch, not from the source tree (its
# --stats names the shader folder it used).
#   tests/install_test.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/terramarch bin/terramarch-view share/terramarch/shaders/render/terrain.frag \
  share/terramarch/scenes/default.json share/terramarch/textures/materials/rock.png \
  share/doc/terramarch/README.md; do
  [[ -e "$prefix/$f" ]] || { echo "FAIL: $f was not installed"; exit 1; }
done
if command -v help2man >/dev/null; then
  for b in terramarch terramarch-view terramarch-bench terramarch-terragen; do
    gzip -t "$prefix/share/man/man1/$b.1.gz" 2>/dev/null || { echo "FAIL: no man page for $b"; exit 1; }
  done
fi
cd "$prefix"
env -u TERRAMARCH_SHADER_DIR -u TERRAMARCH_TEXTURE_DIR "$prefix/bin/terramarch" render \
  share/terramarch/scenes/default.json -o out.png --width 64 --height 36 --spp 1 --stats s.json -q
grep -q "\"shader_dir\": \"$prefix/share/terramarch/shaders\"" s.json ||
  { echo "FAIL: the installed binary read shaders from: $(grep shader_dir s.json)"; exit 1; }
grep -q '"nan_pixels": 0' s.json || { echo "FAIL: NaN pixels"; exit 1; }
[[ -s out.png ]] || { echo "FAIL: no image"; exit 1; }
echo "PASS: installed into $prefix and rendered from it"
