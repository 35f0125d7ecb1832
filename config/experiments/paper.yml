# The experiments of Dey, Shankar, Zeng et al. (sec. "Experiments", their table and results
# figure): the whole system (quadrotor, monocular depth, flow pose) in high clutter (about one
# tree per 6 x 6 m^2) and low clutter (one per 12 x 12 m^2), multiple predictions against the
# single best one, at 2 m/s; ground-truth depth beside them as the ceiling of perception.
# 8 seeds x 250 m = 2000 m per condition (the paper flew about 1 km each).
# In the clean world, with its model (make model PROFILE=clean); paper-realistic.yml is the same
# in the realistic world. Run from the repository's root:
#   thicket experiment --plan config/experiments/paper.yml --out out/experiments/paper
# Format: docs/cli.md.
name: paper
description: >-
  Whole system (monocular depth, flow pose) in high and low clutter, multiple against single
  predictions, ground-truth depth as the ceiling, blind as the floor; 2 m/s, 8 seeds x 250 m
  per condition.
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
  control.pursuit.max_speed_m_s: 2
seeds: 8
illuminations: [summer, winter, overcast, low-sun]  # in turn over the seeds
defaults:
  model_path: out/model/depth_clean.yml
  vehicle: quadrotor
  pose: flow
conditions:
  - name: high-multiple
    label: High clutter, multiple
    perception: monocular
    predictions: multiple
    settings: {world.generator.density_per_m2: 0.0277778}   # one tree per 36 m^2
  - name: high-single
    label: High clutter, single
    perception: monocular
    predictions: single
    settings: {world.generator.density_per_m2: 0.0277778}
  - name: high-groundtruth
    label: High clutter, true depth
    perception: groundtruth-depth
    settings: {world.generator.density_per_m2: 0.0277778}
  - name: high-blind
    label: High clutter, blind
    perception: blind   # the baseline: perception off, straight to the goal
    settings: {world.generator.density_per_m2: 0.0277778}
  - name: low-multiple
    label: Low clutter, multiple
    perception: monocular
    predictions: multiple
    settings: {world.generator.density_per_m2: 0.0069444}   # one tree per 144 m^2
  - name: low-single
    label: Low clutter, single
    perception: monocular
    predictions: single
    settings: {world.generator.density_per_m2: 0.0069444}
  - name: low-groundtruth
    label: Low clutter, true depth
    perception: groundtruth-depth
    settings: {world.generator.density_per_m2: 0.0069444}
  - name: low-blind
    label: Low clutter, blind
    perception: blind
    settings: {world.generator.density_per_m2: 0.0069444}
# Interventions paired over the seeds both flew (table.md: exact conditional test, p-value).
comparisons:
  - {a: high-multiple, b: high-single}
  - {a: low-multiple, b: low-single}
  - {a: high-multiple, b: high-blind}
  - {a: low-multiple, b: low-blind}
