#!/usr/bin/env bash
# Regenerates assets/priors/epic_synth_priors.json, the shipped stable-grasp priors
# (docs/format.md, "Stable-grasp priors"): for each of the 9 EPIC-HIT categories and each hand,
# noise-free `copvk synth` bundles of the category's real CAD template, the first 12 seeds that
# generate, clustered by `copvk priors` in the palm frame. Deterministic: the same binary on the
# same kind of Vulkan device writes the same file.
# Usage: scripts/make_priors.sh [COPVK_BINARY] [EPIC_OBJECTS_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
copvk=${1:-build/apps/copvk/copvk}
objects=${2:-../shared/data/objects/epic}
seeds_per_group=12
output=assets/priors/epic_synth_priors.json

[ -d "$objects" ] || { echo "make_priors.sh: $objects: no EPIC CAD templates there" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bundles=()
for category in bottle bowl can cup glass mug pan plate saucepan; do
  for hand in left right; do
    made=0
    # Some seeds put no frame of the stable grasp in view; synth refuses those, and the next
    # seed is tried.
    for seed in $(seq 1 $((3 * seeds_per_group))); do
      [ "$made" -lt "$seeds_per_group" ] || break
      bundle="$work/${category}_${hand}_$seed"
      if "$copvk" synth -o "$bundle" --seed "$seed" --object "$objects/$category.obj" \
        --category "$category" --hand "$hand" --noise none --scale 0.25 --frames 60 \
        >"$work/log" 2>&1; then
        bundles+=("$bundle")
        made=$((made + 1))
      elif ! grep -q "try another seed" "$work/log"; then
        cat "$work/log" >&2
        exit 1
      fi
    done
    echo "$category $hand: $made bundles"
  done
done
mkdir -p "$(dirname "$output")"
"$copvk" priors "${bundles[@]}" -o "$output" --frame palm
