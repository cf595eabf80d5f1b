#!/usr/bin/env bash
# The main job: install, build, and render the paper's Fig. 9 planet (11 levels, 71.113 % water,
# variance 0.1, roughness 0.65) as a globe and as a map.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
build/bin/planet render --seed 0 --level 11 --size 1024 --view globe -o out/fig9-globe.png
build/bin/planet render --seed 0 --level 11 --size 2048 --view map -o out/fig9-map.png
build/bin/planet stats --seed 0 --level 11
echo "run: wrote out/fig9-globe.png and out/fig9-map.png"
