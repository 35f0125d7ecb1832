# Clutter sweep of the whole system (multiple predictions, flow pose) at 2 m/s, from one tree
# per 16 m^2 to one per 256 m^2 (the paper's high and low clutter are 36 and 144).
# 3 seeds x 200 m per density.
# In the clean world, with its model (make model PROFILE=clean):
#   thicket experiment --plan config/experiments/clutter.yml --out out/experiments/clutter
name: clutter
description: >-
  Whole system at 2 m/s from one tree per 16 m^2 to one per 256 m^2, each beside its blind
  floor; 3 seeds x 200 m each.
settings:
  # The clean world (the defaults until issue 14 made them realistic; docs/results.md):
  # a perfect camera and its model (make model PROFILE=clean), no latency, calm air.
  render.camera.profile: clean
  sim.latency.compute_fixed_s: 0
  sim.latency.transport_s: 0
  sim.quadrotor.gust_model: ou
  sim.quadrotor.gust_sigma_m_s: 0
  sim.quadrotor.mean_wind_m_s: [0, 0, 0]
  sim.flight.distance_m: 200
  control.pursuit.max_speed_m_s: 2
seeds: 3
defaults:
  model_path: out/model/depth_clean.yml
  perception: monocular
  predictions: multiple
  pose: flow
conditions:
  - {name: per-16m2, label: 1 per 16 m^2, settings: {world.generator.density_per_m2: 0.0625}}
  - {name: per-36m2, label: 1 per 36 m^2, settings: {world.generator.density_per_m2: 0.0277778}}
  - {name: per-64m2, label: 1 per 64 m^2, settings: {world.generator.density_per_m2: 0.015625}}
  - {name: per-100m2, label: 1 per 100 m^2, settings: {world.generator.density_per_m2: 0.01}}
  - {name: per-144m2, label: 1 per 144 m^2, settings: {world.generator.density_per_m2: 0.0069444}}
  - {name: per-256m2, label: 1 per 256 m^2, settings: {world.generator.density_per_m2: 0.00390625}}
  # The blind floor at each point of the sweep (perception off, straight to the goal).
  - {name: per-16m2-blind, label: 1 per 16 m^2 blind, perception: blind, predictions: single, settings: {world.generator.density_per_m2: 0.0625}}
  - {name: per-36m2-blind, label: 1 per 36 m^2 blind, perception: blind, predictions: single, settings: {world.generator.density_per_m2: 0.0277778}}
  - {name: per-64m2-blind, label: 1 per 64 m^2 blind, perception: blind, predictions: single, settings: {world.generator.density_per_m2: 0.015625}}
  - {name: per-100m2-blind, label: 1 per 100 m^2 blind, perception: blind, predictions: single, settings: {world.generator.density_per_m2: 0.01}}
  - {name: per-144m2-blind, label: 1 per 144 m^2 blind, perception: blind, predictions: single, settings: {world.generator.density_per_m2: 0.0069444}}
  - {name: per-256m2-blind, label: 1 per 256 m^2 blind, perception: blind, predictions: single, settings: {world.generator.density_per_m2: 0.00390625}}
# Each point against its blind floor, paired over the seeds (table.md: exact test, p-value).
comparisons:
  - {a: per-16m2, b: per-16m2-blind}
  - {a: per-36m2, b: per-36m2-blind}
  - {a: per-64m2, b: per-64m2-blind}
  - {a: per-100m2, b: per-100m2-blind}
  - {a: per-144m2, b: per-144m2-blind}
  - {a: per-256m2, b: per-256m2-blind}
