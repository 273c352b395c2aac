#!/usr/bin/env python3
"""Writes a MANO-shaped .pkl the way the official file is built (chumpy arrays, a sparse
J_regressor when scipy is there), with random values, to test scripts/mano_to_npz.py without
the real model. Usage: write_fake_mano_pkl.py OUT.pkl"""
import pickle
import sys
import types

import numpy as np

# A module named chumpy.ch with a class Ch that pickles as chumpy's does: its state holds 'x'.
chumpy = types.ModuleType("chumpy")
ch = types.ModuleType("chumpy.ch")


class Ch:
    def __init__(self, x):
        self.x = x

    def __getstate__(self):
        return {"x": self.x}


Ch.__module__ = "chumpy.ch"
ch.Ch = Ch
sys.modules["chumpy"], sys.modules["chumpy.ch"] = chumpy, ch

rng = np.random.default_rng(0)
V = 778
J = np.zeros((16, V))
for j in range(16):
    J[j, (j * 40 + np.arange(4)) % V] = 0.25
try:
    import scipy.sparse
    J = scipy.sparse.csc_matrix(J)
except ImportError:
    pass
weights = np.zeros((V, 16))
weights[np.arange(V), np.arange(V) % 16] = 1
model = {
    "v_template": Ch(rng.normal(0, 0.05, (V, 3))), "shapedirs": Ch(rng.normal(0, 1e-3, (V, 3, 10))),
    "posedirs": rng.normal(0, 1e-3, (V, 3, 135)), "J_regressor": J, "weights": Ch(weights),
    "kintree_table": np.array([[2**32 - 1, 0, 1, 2, 0, 4, 5, 0, 7, 8, 0, 10, 11, 0, 13, 14], list(range(16))]),
    "f": np.array([[i % V, (i + 1) % V, (i + 2) % V] for i in range(1538)], dtype=np.uint32),
    "hands_components": rng.normal(0, 0.3, (45, 45)), "hands_mean": rng.normal(0, 0.2, 45),
}
with open(sys.argv[1], "wb") as f:
    pickle.dump(model, f, protocol=2)
