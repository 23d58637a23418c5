#!/usr/bin/env bash
# Renders quad meshes with their faces coloured by base-complex patch and the base complex
# drawn as dark lines (the style of the paper's Figure 11), headless, with Debian's f3d
# under xvfb-run. One PNG per input, named after the input file.
#
#   bash scripts/render_figures.sh [options] [MESH|demo ...]
#
# Without a MESH it renders the figures of the manual: fertility, fandisk and botijo from
# ../shared/meshes and the demo cube (`demo` = the mesh `quad_mesh_structure demo` writes).
# Rerun it on optimizer outputs for before/after pictures, e.g.
#   bash scripts/render_figures.sh --suffix _optimized out/fertility_3357q.off
#
# options (each applies to the MESHes after it):
#   --out-dir DIR         where the PNGs go (default doc/Quad_mesh_structure/fig)
#   --suffix S            appended to the PNG name (default none): NAME$S.png
#   --camera UP,AZ,EL     up axis (+X,-X,+Y,-Y,+Z,-Z), azimuth and elevation in degrees;
#                         default: a preset per model (fertility, fandisk, botijo, cube), else +Y,20,20
#   --resolution W,H      f3d's window before trimming (default 1400,1100)
#   --feature-angle DEG   passed to `quad_mesh_structure base-complex` (feature edges as patch borders)
#   --keep                keep the intermediate PLY/VTK files beside the PNGs
#
# Pipeline per mesh: quad_mesh_structure base-complex MESH OUT.off --patches P.ply
#   -> doc/Quad_mesh_structure/tools/base_complex_figure P.ply F.vtk (patch colours + tubes
#      along the base complex) -> f3d F.vtk --output raw.png -> ImageMagick trims the margin and
#      quantizes to 256 colours (a few hundred KB at most).
# Set QMS_CLI to an existing quad_mesh_structure binary to skip building it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out_dir="$root/doc/Quad_mesh_structure/fig"
suffix=""
camera=""
resolution="1400,1100"
feature=()
keep=0
meshes_dir="$root/../shared/meshes"

# --- tools ------------------------------------------------------------------------------
need=()
command -v f3d >/dev/null 2>&1 || need+=(f3d)
command -v xvfb-run >/dev/null 2>&1 || need+=(xvfb xauth)
[ -x /usr/bin/convert ] && /usr/bin/convert -version 2>/dev/null | grep -q ImageMagick || need+=(imagemagick)
dpkg-query -W -f='${Status}' libgl1-mesa-dri 2>/dev/null | grep -q "install ok installed" || need+=(libgl1-mesa-dri)
if [ ${#need[@]} -gt 0 ]; then
  echo "render_figures: installing ${need[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
bash "$root/scripts/setup.sh"

build="$root/build-figures"
if [ -z "${QMS_CLI:-}" ]; then
  cmake -S "$root" -B "$build/main" -DCMAKE_BUILD_TYPE=Release -DQMS_BUILD_BENCHMARKS=OFF \
        -DQMS_BUILD_EXAMPLES=OFF -DBUILD_TESTING=OFF >/dev/null
  cmake --build "$build/main" -j1 --target quad_mesh_structure >/dev/null
  QMS_CLI="$build/main/bin/quad_mesh_structure"
fi
cmake -S "$root/doc/Quad_mesh_structure" -B "$build/doc" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build/doc" -j1 --target base_complex_figure >/dev/null
figure="$build/doc/bin/base_complex_figure"

# --- per-model camera presets -------------------------------------------------------------
preset() {
  case "$(basename "$1")" in
    fertility*) echo "+Y,15,10" ;;
    fandisk*)   echo "+Z,-30,35" ;;
    botijo*)    echo "-Y,30,15" ;;
    *cube*)     echo "+Z,30,25" ;;
    *)          echo "+Y,20,20" ;;
  esac
}

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

render() { # MESH
  local mesh="$1" name cam up az el png start
  start=$(date +%s)
  if [ "$mesh" = demo ]; then
    "$QMS_CLI" demo --output-dir "$work" >/dev/null
    mesh="$work/demo_cube_shift1.off"
  fi
  [ -f "$mesh" ] || { echo "render_figures: no such mesh '$mesh'" >&2; return 1; }
  name="$(basename "$mesh")"; name="${name%.*}"
  cam="${camera:-$(preset "$mesh")}"
  IFS=, read -r up az el <<<"$cam"
  mkdir -p "$out_dir"
  png="$out_dir/$name$suffix.png"
  "$QMS_CLI" base-complex "$mesh" "$work/$name.layout.off" --patches "$work/$name.patches.ply" \
    ${feature[@]+"${feature[@]}"} | sed 's/^/  /'
  "$figure" "$work/$name.patches.ply" "$work/$name.vtk" | sed 's/^/  /'
  xvfb-run -a -s "-screen 0 1600x1200x24" \
    f3d "$work/$name.vtk" --output="$work/$name.raw.png" --resolution="$resolution" \
        --scalars=rgb --cells --comp=-2 --bg-color=1,1,1 --fxaa --tone-mapping \
        --up="$up" --camera-azimuth-angle="$az" --camera-elevation-angle="$el" --quiet
  /usr/bin/convert "$work/$name.raw.png" -trim +repage -bordercolor white -border 16 -colors 256 "$png"
  if [ "$keep" = 1 ]; then
    cp "$work/$name.patches.ply" "$work/$name.vtk" "$work/$name.layout.off" "$out_dir/"
  fi
  echo "render_figures: $png ($(( $(stat -c %s "$png") / 1024 )) KB, camera $up,$az,$el, $(( $(date +%s) - start )) s)"
}

inputs=0
while [ $# -gt 0 ]; do
  case "$1" in
    --out-dir) out_dir="$(mkdir -p "$2" && cd "$2" && pwd)"; shift 2 ;;
    --suffix) suffix="$2"; shift 2 ;;
    --camera) camera="$2"; shift 2 ;;
    --resolution) resolution="$2"; shift 2 ;;
    --feature-angle) feature=(--feature-angle "$2"); shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,30p' "$0"; exit 0 ;;
    -*) echo "render_figures: unknown option $1" >&2; exit 64 ;;
    *) render "$1"; inputs=$((inputs + 1)); shift ;;
  esac
done
if [ "$inputs" -eq 0 ]; then
  for m in fertility_3357q.off fandisk_qex_897q.obj botijo_miq_qex_1056q.obj; do
    render "$meshes_dir/$m"
  done
  render demo
fi
