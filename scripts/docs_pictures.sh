#!/bin/bash
# Makes docs/images/synth_frames.png (frames of a generated sample with its masks drawn over
# them) and docs/images/report.png (the demo's report in Chromium).
# Needs a built copvk (build/apps/copvk/copvk), oiiotool (openimageio-tools) and
# python3-numpy.
set -euo pipefail
cd "$(dirname "$0")/.."
copvk=${COPVK:-build/apps/copvk/copvk}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$copvk" synth -o "$work/hit" --seed 1 --frames 150 >/dev/null
frames=(10 40 75 100 140)
for f in "${frames[@]}"; do
  name=$(printf "%06d" "$f")
  for kind in images masks/object masks/left-hand masks/right-hand; do
    oiiotool "$work/hit/$kind/$name.png" -d uint8 -o "$work/${kind//\//_}_$name.pnm"
  done
done
/usr/bin/python3 - "$work" "${frames[@]}" <<'PY'
import sys, numpy as np
work, frames = sys.argv[1], [int(f) for f in sys.argv[2:]]
def pnm(path):
    data = open(path, 'rb').read()
    magic, dims, maxval, pixels = data.split(b'\n', 3)
    w, h = map(int, dims.split())
    channels = 3 if magic == b'P6' else 1
    return np.frombuffer(pixels, np.uint8).reshape(h, w, channels).astype(float) / 255
rows = []
for f in frames:
    n = '%06d' % f
    rgb = pnm(f'{work}/images_{n}.pnm')
    obj = pnm(f'{work}/masks_object_{n}.pnm')[..., :1] > 0.5
    hand = (pnm(f'{work}/masks_left-hand_{n}.pnm')[..., :1] > 0.5) | (pnm(f'{work}/masks_right-hand_{n}.pnm')[..., :1] > 0.5)
    masks = rgb * 0.35
    masks = np.where(obj, 0.4 * masks + 0.6 * np.array([1.0, 0.85, 0.0]), masks)
    masks = np.where(hand, 0.4 * masks + 0.6 * np.array([0.2, 0.45, 1.0]), masks)
    rows.append(np.concatenate([rgb, masks], axis=1))
image = (np.concatenate(rows, axis=0) * 255).round().astype(np.uint8)
h, w, _ = image.shape
open(f'{work}/out.ppm', 'wb').write(b'P6\n%d %d\n255\n' % (w, h) + image.tobytes())
PY
oiiotool "$work/out.ppm" --resize 50% -o docs/images/synth_frames.png
echo "wrote docs/images/synth_frames.png"

# docs/images/umetrack_overlay.png: the HOT3D sample's UmeTrack hands from the headset's two
# cameras, wrist axes drawn (x red, y green, z blue).
quest=../shared/data/hot3d_sample/Quest3/P0002_273c2819
if [ -d "$quest" ]; then
  "$copvk" umetrack-overlay "$quest" --frame 7 --camera camera-slam-left -o "$work/left.png"
  "$copvk" umetrack-overlay "$quest" --frame 7 --camera camera-slam-right -o "$work/right.png"
  oiiotool "$work/left.png" "$work/right.png" --mosaic 2x1 --resize 50% -o docs/images/umetrack_overlay.png
  echo "wrote docs/images/umetrack_overlay.png"
fi

# docs/images/report.png: the top of the demo's report (scripts/demo.sh writes it), as headless
# Chromium draws it.
if [[ -f out/demo/report.html ]]; then
  chromium --headless=new --no-sandbox --disable-gpu --hide-scrollbars \
    --user-data-dir="$work/chromium" --window-size=1000,1500 \
    --screenshot="$PWD/docs/images/report.png" "file://$PWD/out/demo/report.html" 2>/dev/null
  echo "wrote docs/images/report.png"
else
  echo "docs_pictures.sh: run scripts/demo.sh first for docs/images/report.png" >&2
fi
