#!/usr/bin/env python3
"""Brings an ldy ONNX model exported before 2026-12-14 to the current export
format, weights untouched: symbolic batch, height and width on the input and
output (older files fixed 1 x 3 x 320 x 320, which onnxruntime enforces), and
the ldy.input_* / ldy.output_* metadata that `ldy export` now writes.
Needs Debian's python3-onnx (not installed by install-deps.sh; only this
one-off uses it).

  /usr/bin/python3 scripts/upgrade-onnx-io.py OLD.onnx NEW.onnx"""
import os
import sys

import onnx

if len(sys.argv) != 3:
    sys.exit(__doc__)
model = onnx.load(sys.argv[1])
meta = {p.key: p.value for p in model.metadata_props}
if meta.get("ldy.model") != "lightDenseYOLO":
    sys.exit(f"{sys.argv[1]}: not an ldy lightDenseYOLO model")
for value, names in ((model.graph.input[0], ("batch", None, "height", "width")),
                     (model.graph.output[0], ("batch", None, "grid_height", "grid_width"))):
    for dim, name in zip(value.type.tensor_type.shape.dim, names):
        if name:
            dim.ClearField("dim_value")
            dim.dim_param = name
channels = model.graph.output[0].type.tensor_type.shape.dim[1].dim_value
classes = int(meta["ldy.classes"])
# The same text as tracker/network_spec.cpp NetworkSpec::io_metadata.
added = {
    "ldy.input_layout": "NCHW float32; H and W any multiple of 32",
    "ldy.input_channels": ("gray: the mean of R, G and B, the same in all three channels"
                           if meta.get("ldy.gray_input") == "1" else "R, G, B"),
    "ldy.input_scale": "x = pixel / 255 (pixels 0..255, x in [0, 1]); no mean subtracted",
    "ldy.output_layout": (f"N x {channels} x H/16 x W/16: per anchor tx, ty, tw, th, objectness logit, "
                          f"then {classes} class logit(s) (YOLO v2)"),
}
for key, value in added.items():
    if key not in meta:
        p = model.metadata_props.add()
        p.key, p.value = key, value
onnx.checker.check_model(model)
tmp = sys.argv[2] + ".tmp"
onnx.save(model, tmp)
os.replace(tmp, sys.argv[2])
