#!/usr/bin/env bash
# Compares the README's headline block (between <!-- headline:begin --> and
# <!-- headline:end -->) with the headline.md that `kanesim study all` wrote.
# Usage: bench/headline_check.sh README.md results/headline.md
set -euo pipefail
readme=$1
headline=$2
block=$(awk '/<!-- headline:end -->/{inside=0} inside{print} /<!-- headline:begin -->/{inside=1}' "$readme")
if [ -z "$block" ]; then
    echo "$readme: no headline block between <!-- headline:begin --> and <!-- headline:end -->" >&2
    exit 1
fi
if ! diff <(printf '%s\n' "$block") "$headline" >&2; then
    echo "$readme: the headline block differs from $headline (kanesim study all; the lines above)" >&2
    exit 1
fi
echo "headline: $readme matches $headline"
