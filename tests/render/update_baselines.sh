#!/bin/sh
# Regenerates tests/render/baselines/*.png and fingerprint.txt from the current renderer.
# Usage: tests/render/update_baselines.sh [BUILD_DIR]   (then look at the images and commit them)
set -eu
build=${1:-build-render}
TALUS_UPDATE_BASELINES=1 "$build/tests/render/render_test" --gtest_filter=Image.MatchesTheBaselines
