#!/bin/sh
# `cmake --install` puts tessera, tessera-studio, the Studio's desktop entry and icon under a
# prefix, and the installed programs run (docs/studio.md). $1 = build tree, $2 = scratch folder.
set -eu
build=$1
prefix=$2/prefix
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" > /dev/null
for f in bin/tessera bin/tessera-studio share/applications/tessera-studio.desktop \
         share/icons/hicolor/scalable/apps/tessera-studio.svg; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f" >&2; exit 1; }
done
desktop=$prefix/share/applications/tessera-studio.desktop
grep -qx 'Exec=tessera-studio %f' "$desktop" || { echo "$desktop: Exec is not tessera-studio" >&2; exit 1; }
grep -qx 'Icon=tessera-studio' "$desktop" || { echo "$desktop: Icon is not tessera-studio" >&2; exit 1; }
grep -q '<svg' "$prefix/share/icons/hicolor/scalable/apps/tessera-studio.svg"
"$prefix/bin/tessera" --version > /dev/null
"$prefix/bin/tessera-studio" --version > /dev/null  # no display needed
echo "installed and ran from $prefix"
