#!/usr/bin/env bash
# The main job: set up, then run the paper scenario end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
python3 -m swarmc.paper --out out/paper
