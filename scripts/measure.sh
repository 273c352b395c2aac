# The measurements scripts/benchmarks.sh and scripts/gpu_bench.sh share; source it, then
# measure OUT HITS with $copvk and $data set: the machine, bench render on the EPIC mug (R 256,
# B 300), bench geometry (T 15-120), a 30-frame stable grasp at the paper's settings (time and
# ADD) and hitbench's first HITS timelines at the paper's settings, each into a file in OUT.
paper=(--frames 30 --iters 200 --render-size 256)

measure() {
  local out=$1 hits=$2
  {
    if git rev-parse --git-dir > /dev/null 2>&1; then
      echo "commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo ' (with uncommitted changes)')"
    else
      echo "commit unknown (not a git checkout)"
    fi
    echo "cpu $(lscpu | sed -n 's/^Model name: *//p' | head -1)"
    echo "cores $(nproc)"
    echo "memory_gib $(free -g | awk '/^Mem:/ {print $2}')"
    echo "date $(date -u +%Y-%m-%d)"
  } > "$out/machine.txt"
  "$copvk" devices > "$out/devices.txt"
  "$copvk" bench render --mesh "$data/objects/epic/mug.obj" --size 256 --batch 300 --repeat 3 \
    > "$out/render.json"
  "$copvk" bench geometry --mesh "$data/objects/epic/mug.obj" --frames 15,30,60,120 --repeat 3 \
    > "$out/geometry.jsonl"
  "$copvk" synth -o "$out/grasp" --seed 7 --object "$data/objects/epic/mug.obj" \
    --category mug --timeline static:40,unstable:20,stable:60 > /dev/null
  "$copvk" run "$out/grasp" -o "$out/grasp_run" --progress none "${paper[@]}"
  "$copvk" eval "$out/grasp_run" "$out/grasp" --json "$out/grasp_eval.json" > /dev/null
  "$copvk" hitbench -o "$out/hitbench" --hits "$hits" --length 60 --methods cop "${paper[@]}" \
    > /dev/null
}
