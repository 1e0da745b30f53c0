#!/usr/bin/env bash
# The command-line contract of sl2spv, sltell and slrender.
set -u
bin="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; else echo "ok: $1"; fi; }

# Several shaders into a folder, with GLSL and info; every module validated in process.
"$bin/sl2spv" -o "$tmp/out" --glsl "$tmp/out" --info "$tmp/out" "$src"/shaders/*.sl
check "sl2spv compiles every standard shader" '[ $? -eq 0 ] && [ -s "$tmp/out/plastic.spv" ]'
check "spirv-val accepts the module" 'spirv-val --target-env vulkan1.2 "$tmp/out/plastic.spv"'
check "info names the class" 'grep -q "\"class\": \"light\"" "$tmp/out/spotlight.json"'
# A second compile of the same shader takes its SPIR-V from the cache, byte for byte.
SLVK_CACHE_DIR="$tmp/cache" "$bin/sl2spv" -o "$tmp/first.spv" "$src"/shaders/plastic.sl
SLVK_CACHE_DIR="$tmp/cache" "$bin/sl2spv" -o "$tmp/second.spv" "$src"/shaders/plastic.sl
check "the SPIR-V cache gives the same module" \
  '[ -n "$(ls "$tmp/cache/spirv")" ] && cmp -s "$tmp/first.spv" "$tmp/second.spv" && cmp -s "$tmp/first.spv" "$tmp/out/plastic.spv"'

# Errors: exit 1, file:line:col, the line and a caret.
printf 'surface bad()\n{\n  Ci = Cs * nosuch;\n}\n' > "$tmp/bad.sl"
"$bin/sl2spv" --check "$tmp/bad.sl" 2> "$tmp/err.txt"
rc=$?
check "sl2spv exits 1 on an error" '[ $rc -eq 1 ]'
check "diagnostic format" 'grep -q "bad.sl:3:13: error: unknown identifier .nosuch." "$tmp/err.txt"'
check "caret under the column" 'grep -qx "            ^" "$tmp/err.txt"'

# -D and -I reach the preprocessor.
mkdir -p "$tmp/inc"
printf '#define GAIN 2\n' > "$tmp/inc/gain.h"
printf '#include <gain.h>\nsurface g() { Ci = Cs * GAIN * SCALE; Oi = Os; }\n' > "$tmp/g.sl"
check "-I and -D" '"$bin/sl2spv" --check -I "$tmp/inc" -DSCALE=3 "$tmp/g.sl"'

# sltell prints parameters with defaults.
"$bin/sltell" plastic > "$tmp/tell.txt"
check "sltell" 'grep -q "\"roughness\" \"uniform float\"" "$tmp/tell.txt" && grep -q "Default value: 0.1" "$tmp/tell.txt"'

# slrender: the RIB's Display names the file; -o overrides; --res changes the size.
cat > "$tmp/s.rib" <<RIB
Format 64 48 1
Display "$tmp/from_rib.tif" "file" "rgba"
Projection "perspective" "fov" [30]
Translate 0 0 6
WorldBegin
LightSource "distantlight" 1
Surface "plastic"
Sphere 1 -1 1 360
WorldEnd
RIB
check "slrender writes the Display file" '"$bin/slrender" "$tmp/s.rib" 2>/dev/null && [ -s "$tmp/from_rib.tif" ]'
check "slrender -o and --res" '"$bin/slrender" "$tmp/s.rib" -o "$tmp/o.png" --res 32x24 2>/dev/null && [ -s "$tmp/o.png" ]'
check "slrender fails without a scene" '! "$bin/slrender" 2>/dev/null'
# Without its image writer slrender says why and fails; it does not crash.
SLVK_IMAGE_WRITER=/nonexistent/writer "$bin/slrender" "$tmp/s.rib" -o "$tmp/np.png" 2> "$tmp/np.txt"
rc=$?
check "slrender without the image writer: exit 1 and a message" '[ $rc -eq 1 ] && grep -q "cannot start the image writer" "$tmp/np.txt"'
# A picture that cannot be written (a folder is in the way) is an error, and neither the
# renderer (TIFF) nor the image process (PNG) leaves a partial file.
mkdir -p "$tmp/taken.png" "$tmp/taken.tif"
"$bin/slrender" "$tmp/s.rib" -o "$tmp/taken.png" 2> "$tmp/taken_png.txt"; rc_png=$?
"$bin/slrender" "$tmp/s.rib" -o "$tmp/taken.tif" 2> "$tmp/taken_tif.txt"; rc_tif=$?
check "an unwritable picture: exit 1, 'cannot write', no partial file" '[ $rc_png -eq 1 ] && [ $rc_tif -eq 1 ] && grep -q "cannot write" "$tmp/taken_png.txt" && grep -q "cannot write" "$tmp/taken_tif.txt" && ! ls "$tmp" | grep -q partial'
# A TIFF of the whole frame is the renderer's own: no image process starts for it.
check "slrender writes a TIFF without the image writer" 'SLVK_IMAGE_WRITER=/nonexistent/writer "$bin/slrender" "$tmp/s.rib" -o "$tmp/own.tif" 2>/dev/null && [ -s "$tmp/own.tif" ] && ! ls "$tmp"/own.tif.partial-* 2>/dev/null'
"$bin/slrender" "$tmp/s.rib" -o "$tmp/st.png" --stats > "$tmp/stats.txt" 2>/dev/null
check "slrender --stats prints the life cycle and cache tables" 'grep -q "^Life cycle" "$tmp/stats.txt" && grep -q "^  evaluate + hide" "$tmp/stats.txt" && grep -q "^  bound instance" "$tmp/stats.txt"'
check "slrender --stats splits cold start and device time" 'grep -q "^Cold start" "$tmp/stats.txt" && grep -q "^Device time" "$tmp/stats.txt"'
# slrender starts itself again with glibc's huge-page heap (restartWithHugePageHeap); the
# programs it runs see the environment it was given, without the tunable or the marker.
cat > "$tmp/env_helper.sh" <<'SH'
while read detail data; do
  printf '%s|%s\n' "${GLIBC_TUNABLES-unset}" "${SLVK_HEAP_TUNABLES-unset}" > "$1"
  printf '\377'
done
SH
sed "s|^Surface \"plastic\"|Procedural \"RunProgram\" [\"sh $tmp/env_helper.sh $tmp/env_seen.txt\" \"\"] [-1 1 -1 1 -1 1]|" \
  "$tmp/s.rib" > "$tmp/env.rib"
GLIBC_TUNABLES=glibc.malloc.check=0 "$bin/slrender" "$tmp/env.rib" -o "$tmp/env1.tif" 2>/dev/null
check "a program slrender runs sees GLIBC_TUNABLES as the caller set it" '[ "$(cat "$tmp/env_seen.txt")" = "glibc.malloc.check=0|unset" ]'
rm -f "$tmp/env_seen.txt"
env -u GLIBC_TUNABLES "$bin/slrender" "$tmp/env.rib" -o "$tmp/env2.tif" 2>/dev/null
check "... and unset where the caller had not set it" '[ "$(cat "$tmp/env_seen.txt")" = "unset|unset" ]'

# A two-frame RIB: the depth pass from the light, MakeShadow, the beauty pass. -o names
# the picture, not the depth file.
mkdir -p "$tmp/shadow" && (cd "$tmp/shadow" && "$bin/slrender" "$src/tests/scenes/shadowed_spot.rib" -o beauty.png --stats > stats.txt 2> err.txt)
check "slrender renders a depth pass, MakeShadow and the beauty pass in one call" '[ -s "$tmp/shadow/beauty.png" ] && [ -s "$tmp/shadow/shadowed_spot.z" ] && [ -s "$tmp/shadow/shadowed_spot.shd" ] && [ ! -e "$tmp/shadow/shadowed_spot.png" ]'
check "slrender --stats reports the texture cache" 'grep -q "^Texture cache" "$tmp/shadow/stats.txt" && grep -q "1 maps of 1 names" "$tmp/shadow/stats.txt"'
# sltex makes a mip-mapped texture; a bad option is refused.
"$bin/slrender" "$tmp/s.rib" -o "$tmp/pic.tif" 2>/dev/null
check "sltex makes a texture" '"$bin/sltex" -mode periodic -filter box "$tmp/pic.tif" "$tmp/pic.tx" && [ -s "$tmp/pic.tx" ]'
check "sltex refuses an unknown wrap mode" '! "$bin/sltex" -smode sideways "$tmp/pic.tif" "$tmp/bad.tx" 2>/dev/null'
# SIGINT stops a long frame between grids: exit 130, a message, no picture.
timeout --preserve-status -s INT 3 "$bin/slrender" --demo --res 4096x3072 -o "$tmp/long.tif" 2> "$tmp/int.txt"
rc=$?
check "slrender stops on SIGINT with 130, says so and writes nothing" '[ $rc -eq 130 ] && grep -q "stopped by a signal" "$tmp/int.txt" && [ ! -e "$tmp/long.tif" ] && ! ls "$tmp"/long.tif.partial-* 2>/dev/null'
exit $fail
