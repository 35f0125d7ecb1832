%YAML:1.0
---
kind: other
format_version: 1
width_px: 320
height_px: 240
patch_px: 16
groups:
   -
      name: laws
      offset: 0
      dims: 36
target: log
min_depth_m: 5.0000000000000000e-01
max_depth_m: 30.
regressor:
   type: linear
   format_version: 1
   feature_count: 36
   st