#!/usr/bin/env python3
"""Converts the official MANO model (MANO_RIGHT.pkl or MANO_LEFT.pkl from mano.is.tue.mpg.de,
which copvk cannot redistribute) into the .npz copvk reads (apps/io/mano_io.h).

Usage: mano_to_npz.py MANO_RIGHT.pkl OUT.npz

Needs only Debian's python3-numpy and python3-scipy. The .pkl holds chumpy arrays; chumpy is not
installable on current Pythons, so its classes are replaced while unpickling by a stub that
keeps their state, and each array is taken from that state ('x', as chumpy stores it)."""
import pickle
import sys

import numpy as np

KEYS = {  # name: expected shape (None: any length)
    "v_template": (None, 3), "shapedirs": (None, 3, 10), "posedirs": (None, 3, 135),
    "J_regressor": (16, None), "weights": (None, 16), "kintree_table": (2, 16),
    "f": (None, 3), "hands_components": (45, 45), "hands_mean": (45,),
}


class ChumpyStub:
    """Stands in for any chumpy class: keeps what the pickle restores."""

    def __init__(self, *args, **kwargs):
        self.args = args

    def __setstate__(self, state):
        self.state = state


class StubbingUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if module == "chumpy" or module.startswith("chumpy."):
            return ChumpyStub
        return super().find_class(module, name)


def as_array(value, key):
    if isinstance(value, ChumpyStub):
        state = getattr(value, "state", None)
        if isinstance(state, dict) and "x" in state:
            return np.asarray(state["x"], dtype=np.float64)
        raise SystemExit(f"mano_to_npz: {key}: a chumpy object without its array ('x')")
    if hasattr(value, "toarray"):  # scipy sparse (J_regressor)
        return np.asarray(value.toarray(), dtype=np.float64)
    return np.asarray(value)


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    with open(sys.argv[1], "rb") as f:
        model = StubbingUnpickler(f, encoding="latin1").load()
    out = {}
    for key, shape in KEYS.items():
        if key not in model:
            raise SystemExit(f"mano_to_npz: {sys.argv[1]} has no '{key}'; is it a MANO model?")
        a = as_array(model[key], key)
        if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
            raise SystemExit(f"mano_to_npz: {key} has shape {a.shape}; expected {shape}")
        # C order: scipy's toarray() gives Fortran order, which copvk's reader rejects.
        out[key] = np.ascontiguousarray(a, dtype=np.int64 if key in ("f", "kintree_table") else np.float64)
    out["kintree_table"][0, 0] = -1  # MANO stores the root's parent as 2^32 - 1
    np.savez(sys.argv[2], **out)
    print(f"wrote {sys.argv[2]}: {out['v_template'].shape[0]} vertices, {out['f'].shape[0]} faces")


main()
