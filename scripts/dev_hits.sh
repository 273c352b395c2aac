#!/usr/bin/env bash
# Runs copvk on the development bundles of the independent generator (../shared/data/dev_hits)
# and evaluates them together: scripts/dev_hits.sh OUT_DIR [run options...]. Report its tables
# in docs/benchmarks.md on every solver change; never tune to them (the held-out bundles of the
# same kind decide).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/dev_hits.sh OUT_DIR [run options...]}
shift
copvk=${COPVK:-build/apps/copvk/copvk}
hits=../shared/data/dev_hits
[[ -d $hits ]] || { echo "dev_hits.sh: $hits is absent" >&2; exit 2; }
pairs=()
for b in "$hits"/*/; do
  name=$(basename "$b")
  "$copvk" run "$b" -o "$out/$name" --progress none "$@"
  pairs+=("$out/$name" "$b")
done
"$copvk" eval "${pairs[@]}" --json "$out/metrics.json"
