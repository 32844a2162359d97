#!/usr/bin/env bash
# The main job: set up, build, and run the headless drop benchmark on its embedded default
# scene (a 0.5 m glass spot dropped 4 m onto the ground in Bullet, 60 Hz), printing a summary
# and the JSON line. Extra arguments go to drop_benchmark (see docs/tools.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/examples/drop_benchmark "$@"
