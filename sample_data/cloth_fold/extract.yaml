kind: cloth_edge
colour:
  hue_deg:
  - 295.0
  - 345.0
  saturation_min: 0.45
region:
  z:
  - -0.01
  - 0.25
curve:
  surface_offset_m: 0.0
  reference_point:
  - 0.75
  - 0.35
