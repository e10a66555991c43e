#!/usr/bin/env bash
# Regenerates docs/synthetic_contact_sheet.jpg: typical synthetic frames (RGB, depth, bird's-eye
# cloud) of each sequence kind, rendered by `tessera render-frame` from a fresh `tessera synth`
# run, and as the last row the real PCL grabber frame of ../shared/realdata to compare with.
# Needs ImageMagick's `montage` (not a build dependency), installed here when missing.
# Usage: scripts/contact_sheet.sh [build dir] [config]
set -euo pipefail
if ! command -v montage >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "contact_sheet: needs ImageMagick's montage; run as root or: apt-get install imagemagick" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends imagemagick >/dev/null
fi
build=${1:-build/release}
config=${2:-sample_data/tiny.json}
tessera=$build/app/cli/tessera
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$tessera" synth --config "$config" --out "$work/synth" -q
"$tessera" init "$work/p.db" -q
# One recording of each kind: the first person's four sequences and the first home scene.
mapfile -t picks < <(ls "$work/synth/recordings" | grep -E '_seq[1-4]$' | head -4; ls "$work/synth/recordings" | grep '^home_' | head -1)
for name in "${picks[@]}"; do "$tessera" import --project "$work/p.db" -q "$work/synth/recordings/$name"; done
real=../shared/realdata/pcl-grabber
recordings=${#picks[@]}
if [ -d "$real" ]; then
  "$tessera" import --project "$work/p.db" -q --format grabber "$real"
  recordings=$((recordings + 1))
fi
tiles=()
for id in $(seq 1 "$recordings"); do
  frames=$("$tessera" frames --project "$work/p.db" --recording "$id" --json |
    /usr/bin/python3 -c 'import json,sys; f=json.load(sys.stdin)["frames"]; print(f[len(f)//2]["index"] if f else 0)')
  for view in rgb depth cloud; do
    "$tessera" render-frame --project "$work/p.db" --recording "$id" --frame "$frames" \
      --view "$view" --out "$work/${id}_$view.png" -q
    tiles+=("$work/${id}_$view.png")
  done
done
montage "${tiles[@]}" -tile 3x -geometry 340x284+4+4 -background "#202020" -quality 85 docs/synthetic_contact_sheet.jpg
echo "wrote docs/synthetic_contact_sheet.jpg (rows: ${picks[*]}; then the real frame if present)"
