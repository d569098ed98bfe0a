"""NVIDIA's flip-evaluator (LDR-FLIP) on one reference/test PNG pair, for
tests/metrics/flip_parity_test.cpp.

Usage: python run_flip_evaluator.py REFERENCE.png TEST.png OUT_PREFIX
Writes OUT_PREFIX.txt ("mean ppd width height version") and OUT_PREFIX.f32 (the per-pixel
map, float32, native byte order, row 0 on top). The evaluator's defaults are kept on purpose
(its standard viewing conditions), so the test also checks that ours match them.
"""
import importlib.metadata
import sys

import flip_evaluator as flip
import numpy as np


def main():
    reference, test, out_prefix = sys.argv[1:4]
    # PNG inputs are LDR and sRGB-encoded: the evaluator decodes them to linear itself.
    error_map, mean, parameters = flip.evaluate(reference, test, "LDR", applyMagma=False)
    error_map = np.ascontiguousarray(error_map[:, :, 0], dtype=np.float32)
    error_map.tofile(out_prefix + ".f32")
    version = importlib.metadata.version("flip-evaluator")
    with open(out_prefix + ".txt", "w") as f:
        f.write(f"{mean!r} {parameters['ppd']!r} {error_map.shape[1]} {error_map.shape[0]} {version}\n")


if __name__ == "__main__":
    main()
