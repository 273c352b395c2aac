// Tile lists up to this long are put in face order by ranking within one subgroup
// (bin_order.comp): with lavapipe's 8-wide subgroups its longest loop then runs about
// 1,024² / 32 + 1,024 / 8 times, well below lavapipe's 65,535-iteration cap. Longer lists are
// sorted first (bin_sort_step.comp). Mirrors kRankedListLength in silhouette_renderer.cpp.
const uint RANKED_LIST_LENGTH = 1024u;
