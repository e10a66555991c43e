#!/bin/sh
# Regenerates the Studio's screenshots in docs/images/ (docs/studio.md) from the main job's
# projects (run scripts/demo.sh first), under xvfb-run: each view opened with --view, the screen
# grabbed with ImageMagick's import.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
studio="$root/build/release/app/studio/tessera-studio"
demo="$root/build/demo"
for f in "$studio" "$demo/demo.db" "$demo/detect.db"; do
  [ -e "$f" ] || { echo "$f: missing (build and run scripts/demo.sh first)" >&2; exit 2; }
done
# ImageMagick is only for this script, so the project's install does not carry it.
if ! command -v import >/dev/null && [ "$(id -u)" = 0 ]; then
  apt-get install -y -q imagemagick >/dev/null
fi
command -v xvfb-run >/dev/null && command -v import >/dev/null ||
  { echo "screenshots need xvfb-run and ImageMagick's import (apt-get install imagemagick)" >&2; exit 2; }
shot() {  # shot NAME ARGS...: the screen after the Studio has opened with ARGS
  name=$1; shift
  xvfb-run -a -s "-screen 0 1280x760x24" sh -c '
    "$0" "$@" & pid=$!
    sleep 4
    import -window root "'"$root/docs/images/$name"'.png"
    kill $pid' "$studio" "$@"
  echo "wrote docs/images/$name.png"
}
shot studio_annotate "$demo/demo.db" --annotator carol --view annotate
shot studio_recordings "$demo/detect.db" --view recordings
shot studio_summary "$demo/demo.db" --view summary
shot studio_review "$demo/demo.db" --annotator curator --view review
shot studio_results "$demo/demo.db" --view results
