#!/usr/bin/env bash
# Runs one libFuzzer target on its seeds: usage  run_fuzz.sh BINARY NAME SECONDS [libFuzzer flags...]
# Seeds: fuzz/seeds/NAME (small, in the repository) plus the project's own files and, where
# ../shared (or IRK_SHARED_DIR) is present, its real robots and point clouds, copied beside the
# binary. New inputs go to corpus/NAME beside the binary. Exits non-zero on any finding.
set -euo pipefail
bin=$1 name=$2 seconds=$3
shift 3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
shared=${IRK_SHARED_DIR:-$root/../shared}
out=$(dirname "$bin")
work="$out/corpus/$name" seeds="$out/seeds/$name"
rm -rf "$seeds"
mkdir -p "$work" "$seeds"
cp "$here/seeds/$name/"* "$seeds/" 2>/dev/null || true
prefix() {  # prefix BYTE FILE DEST: the point-cloud target reads its first byte as the format
  { printf "\\x$1"; head -c 200000 "$2"; } > "$3"
}
case $name in
  urdf)
    cp "$root"/robots/*/*.urdf "$seeds/"
    if [ -d "$shared/robots" ]; then find "$shared/robots" -name '*.urdf' -exec cp {} "$seeds/" \; ; fi ;;
  scenario)
    cp "$root"/data/scenarios/*.yaml "$seeds/" ;;
  mesh)  # the first byte picks the extension: 00 .stl, 01 .obj, 02 .ply, 03 .dae, 04 .gltf
    for f in "$root"/data/meshes/*.obj; do prefix 01 "$f" "$seeds/$(basename "$f")"; done
    if [ -d "$shared/robots" ]; then
      while IFS= read -r f; do
        case ${f,,} in
          *.stl) b=00 ;; *.obj) b=01 ;; *.dae) b=03 ;; *.gltf) b=04 ;; *) continue ;;
        esac
        prefix $b "$f" "$seeds/$(basename "$f")"
      done < <(find "$shared/robots" -type f \( -iname '*.stl' -o -iname '*.obj' -o -iname '*.dae' -o -iname '*.gltf' \))
    fi ;;
  point_cloud)
    for f in "$root"/data/pointclouds/*.ply; do prefix 01 "$f" "$seeds/$(basename "$f")"; done
    if [ -d "$shared/pointclouds" ]; then
      while IFS= read -r f; do prefix 00 "$f" "$seeds/$(basename "$f")"; done < <(find "$shared/pointclouds" -name '*.pcd')
    fi ;;
esac
if [ ! -d "$shared" ]; then echo "run_fuzz: $shared is absent; seeding from the project's own files only"; fi
echo "run_fuzz: $name for ${seconds}s with $(ls "$seeds" | wc -l) seeds and $(ls "$work" | wc -l) corpus inputs"
export LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
exec "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -max_len=65536 -print_final_stats=1 \
  "$@" "$work" "$seeds"
