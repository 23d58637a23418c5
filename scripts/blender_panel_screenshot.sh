#!/usr/bin/env bash
# The manual's screenshot of the Blender add-on's redo panel (Blender under Xvfb):
#   bash scripts/blender_panel_screenshot.sh [BUILD_DIR] [OUT.png]
# BUILD_DIR (default build) holds the Python module in BUILD_DIR/python. Needs blender, xvfb.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
out="${2:-$root/doc/Quad_mesh_structure/fig/blender_panel.png}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# A saved empty scene: Blender shows no splash screen when it opens a file.
blender -b --factory-startup --python-expr \
  "import bpy; bpy.ops.wm.save_as_mainfile(filepath='$tmp/start.blend')" > /dev/null
xvfb-run -a -s "-screen 0 1280x800x24" blender "$tmp/start.blend" --enable-event-simulate \
  --python "$root/blender/tools/screenshot_panel.py" -- "$build/python" "$root/blender" \
  "$root/../shared/meshes/botijo_miq_qex_1056q.obj" "$out" 2>&1 | grep '^screenshot:'
