# The camera profile (render.camera.profile, docs/camera.md) in the loop: the whole system
# (multiple predictions, flow pose) in high clutter with clean images and its clean model,
# against realistic images with a model trained on realistic images, and with the clean
# model (trained on images the camera never delivers); true depth and blind beside them in
# the realistic world. 8 seeds x 250 m per condition. The models: make model (realistic,
# out/model/depth.yml) and make model PROFILE=clean (out/model/depth_clean.yml).
#   thicket experiment --plan config/experiments/camera.yml --out out/experiments/camera
name: camera
description: >-
  Whole system in high clutter, clean against realistic camera images (its own model, and the
  clean model); true depth and blind in the realistic world; 8 seeds x 250 m per condition.
settings:
  # The clean world (the defaults until issue 14 made them realistic; docs/results.md):
  # a perfect camera and its model (make model PROFILE=clean), no latency, calm air.
  render.camera.profile: clean
  sim.latency.compute_fixed_s: 0
  sim.latency.transport_s: 0
  sim.quadrotor.gust_model: ou
  sim.quadrotor.gust_sigma_m_s: 0
  sim.quadrotor.mean_wind_m_s: [0, 0, 0]
  sim.flight.distance_m: 250
seeds: 8
defaults:
  model_path: out/model/depth_clean.yml
  perception: monocular
  predictions: multiple
  pose: flow
  settings: {world.generator.density_per_m2: 0.0277778}
conditions:
  - {name: clean, label: clean images}
  - name: realistic
    label: realistic images, realistic model
    model_path: out/model/depth.yml
    settings: {render.camera.profile: realistic}
  - name: realistic-clean-model
    label: realistic images, clean model
    settings: {render.camera.profile: realistic}
  - name: realistic-true-depth
    label: realistic world, true depth
    perception: groundtruth-depth
    predictions: single
    settings: {render.camera.profile: realistic}
  - name: realistic-blind
    label: realistic world, blind
    perception: blind
    predictions: single
    settings: {render.camera.profile: realistic}
comparisons:
  - {a: realistic, b: clean}
  - {a: realistic-clean-model, b: realistic}
  - {a: realistic, b: realistic-blind}
