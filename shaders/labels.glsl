// Target labels, 4 per uint (byte i of word w is pixel 4w + i): 0 background, 1 object, 2 ignored.
const uint LABEL_OBJECT = 1u;
const uint LABEL_IGNORED = 2u;
uint label_at(uint pixel) { return (labels[pixel >> 2u] >> (8u * (pixel & 3u))) & 0xffu; }
