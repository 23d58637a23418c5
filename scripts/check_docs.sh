#!/usr/bin/env bash
# Builds the Doxygen documentation of the package and fails on any Doxygen warning.
#
#   bash scripts/check_docs.sh [OUTPUT_DIR]      (default: build-docs/ in the checkout)
#
# Installs doxygen and graphviz (for the \dot diagrams) with apt-get when missing. The HTML
# lands in OUTPUT_DIR/html, the warnings in OUTPUT_DIR/doxygen_warnings.log. Exit status:
# 0 without warnings; 1 if Doxygen warned about our headers or manual pages (each warning is
# printed); 2 if doxygen could not run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build-docs}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

missing=()
command -v doxygen >/dev/null 2>&1 || missing+=(doxygen)
command -v dot >/dev/null 2>&1 || missing+=(graphviz)
if [ ${#missing[@]} -gt 0 ]; then
  echo "check_docs: installing ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

log="$out/doxygen_warnings.log"
rm -f "$log"
cd "$root/doc/Quad_mesh_structure"
start=$(date +%s)
set +e
QMS_DOC_OUTPUT="$out" doxygen Doxyfile
status=$?
set -e
echo "check_docs: doxygen $(doxygen --version) took $(( $(date +%s) - start )) s, HTML in $out/html/index.html"
if [ ! -f "$log" ]; then
  echo "check_docs: doxygen wrote no log (exit $status)" >&2
  exit 2
fi
# All of doxygen's inputs are ours (INPUT in the Doxyfile lists our headers and pages), so
# every line in the log is a warning about them (continuation lines start with blanks).
if grep -q . "$log"; then
  echo "check_docs: $(grep -c '^/' "$log") doxygen warning(s) in our headers or pages:" >&2
  cat "$log" >&2
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "check_docs: doxygen failed (exit $status)" >&2
  exit 2
fi
echo "check_docs: no doxygen warnings"
