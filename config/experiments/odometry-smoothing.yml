# The downward odometry's whole-image alignment on frames smoothed further (docs/results.md,
# "Faint ground under the realistic camera"): by a Gaussian of 3 px (the default) against the
# frames as tracked (the odometry before), in the realistic world of paper-realistic.yml (high
# clutter, multiple predictions, flow pose).
# The true pose is the ceiling, blind perception the floor. 8 seeds x 250 m per condition.
# Run from the repository's root (make run trains the model, out/model/depth.yml):
#   thicket experiment --plan config/experiments/odometry-smoothing.yml --out out/experiments/smoothing
name: odometry-smoothing
description: >-
  The downward odometry's whole-image alignment on smoothed frames against the frames as
  tracked, in the realistic world, high clutter; 8 seeds x 250 m per condition.
settings:
  sim.flight.distance_m: 250
  control.pursuit.max_speed_m_s: 2
  render.camera.profile: realistic
  sim.latency.compute_fixed_s: 0.05
  sim.latency.transport_s: 0.05
  sim.quadrotor.gust_model: dryden
  sim.quadrotor.gust_sigma_m_s: 0.5
  sim.quadrotor.mean_wind_m_s: [0, 1, 0]
  world.generator.density_per_m2: 0.0277778   # one tree per 36 m^2
seeds: 8
illuminations: [summer, winter, overcast, low-sun]
defaults:
  vehicle: quadrotor
  pose: flow
  model_path: out/model/depth.yml
conditions:
  - name: smoothed
    label: Whole image smoothed by 3 px (the default)
    perception: monocular
    predictions: multiple
  - name: before
    label: Whole image as tracked (the odometry before)
    perception: monocular
    predictions: multiple
    settings:
      odometry.flow.whole_image_smooth_sigma_px: 0
  - name: true-pose
    label: True pose (ceiling)
    perception: monocular
    predictions: multiple
    pose: groundtruth
  - name: blind
    label: Blind (floor)
    perception: blind
# Interventions paired over the seeds both flew (table.md: exact conditional test, p-value).
comparisons:
  - {a: smoothed, b: before}
  - {a: smoothed, b: blind}
