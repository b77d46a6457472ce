#!/usr/bin/env bash
# Installs what is missing, builds hquad, and runs the main job on the
# project's own sample mesh (data/sample.obj, a trefoil-knot tube made by
# scripts/make_sample.py). Results go to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/hquad info data/sample.obj
./build/hquad field data/sample.obj -c data/sample_constraints.json -o out/sample_field.ply --json > out/sample_field.json
./build/hquad remesh data/sample.obj out/sample_quads.obj -c data/sample_constraints.json \
  --target-vertices 3000 --report out/sample_report.json
./build/hquad remesh data/sample.obj out/sample_conforming.obj -c data/sample_constraints.json \
  --target-vertices 3000 --conforming -q
echo "demo: wrote out/sample_quads.obj (the quad-dominant remesh), out/sample_report.json,"
echo "      out/sample_conforming.obj (the same, conforming: quads and triangles only),"
echo "      out/sample_field.ply (the harmonic field as vertex property 'u') and out/sample_field.json"
