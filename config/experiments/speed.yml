# Speed sweep of the whole system (multiple predictions, flow pose) in high clutter (one tree
# per 36 m^2), 1 to 5 m/s: how the distance between interventions falls with speed (the
# paper flew at about 2 m/s). 5 seeds x 200 m per speed.
# In the clean world, with its model (make model PROFILE=clean):
#   thicket experiment --plan config/experiments/speed.yml --out out/experiments/speed
name: speed
description: >-
  Whole system in high clutter at 1, 2, 3, 4 and 5 m/s, each beside its blind floor; 5 seeds
  x 200 m per speed.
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
seeds: 5
defaults:
  model_path: out/model/depth_clean.yml
  perception: monocular
  predictions: multiple
  pose: flow
  settings: {world.generator.density_per_m2: 0.0277778}
conditions:
  - {name: speed-1, label: 1 m/s, settings: {control.pursuit.max_speed_m_s: 1}}
  - {name: speed-2, label: 2 m/s, settings: {control.pursuit.max_speed_m_s: 2}}
  - {name: speed-3, label: 3 m/s, settings: {control.pursuit.max_speed_m_s: 3}}
  - {name: speed-4, label: 4 m/s, settings: {control.pursuit.max_speed_m_s: 4}}
  - {name: speed-5, label: 5 m/s, settings: {control.pursuit.max_speed_m_s: 5}}
  # The blind floor at each point of the sweep (perception off, straight to the goal).
  - {name: speed-1-blind, label: 1 m/s blind, perception: blind, predictions: single, settings: {control.pursuit.max_speed_m_s: 1}}
  - {name: speed-2-blind, label: 2 m/s blind, perception: blind, predictions: single, settings: {control.pursuit.max_speed_m_s: 2}}
  - {name: speed-3-blind, label: 3 m/s blind, perception: blind, predictions: single, settings: {control.pursuit.max_speed_m_s: 3}}
  - {name: speed-4-blind, label: 4 m/s blind, perception: blind, predictions: single, settings: {control.pursuit.max_speed_m_s: 4}}
  - {name: speed-5-blind, label: 5 m/s blind, perception: blind, predictions: single, settings: {control.pursuit.max_speed_m_s: 5}}
# Each point against its blind floor, paired over the seeds (table.md: exact test, p-value).
comparisons:
  - {a: speed-1, b: speed-1-blind}
  - {a: speed-2, b: speed-2-blind}
  - {a: speed-3, b: speed-3-blind}
  - {a: speed-4, b: speed-4-blind}
  - {a: speed-5, b: speed-5-blind}
