# Three of the defaults that shape the closed loop, each tested against them on the same
# seeds in the realistic world (high clutter, multiple predictions): the planner's vehicle
# radius (planning.planner.vehicle_radius_m, 0.5 m), the fading memory's time constant
# (planning.memory.tau_s, 1.5 s) and the odometry's flat field
# (odometry.flow.flat_field_sigma_px, 12 px). 10 km per condition with --seeds 40
# (docs/results.md, "Planner margin, memory and flat field"). From the repository's root:
#   thicket experiment --plan config/experiments/planner-odometry-realistic.yml \
#       --out out/experiments/planner-odometry-realistic --seeds 40
name: planner-odometry-realistic
description: >-
  the whole system in high clutter, realistic world (as paper-realistic.yml's high-multiple),
  against a larger planner margin, a longer memory and the odometry without its flat field,
  with the true-depth ceiling and the blind floor; 8 seeds x 250 m per condition.
settings:
  sim.flight.distance_m: 250
  control.pursuit.max_speed_m_s: 2
  render.camera.profile: realistic
  sim.latency.compute_fixed_s: 0.05
  sim.latency.transport_s: 0.05
  sim.quadrotor.gust_model: dryden
  sim.quadrotor.gust_sigma_m_s: 0.5
  sim.quadrotor.mean_wind_m_s: [0, 1, 0]
seeds: 8
illuminations: [summer, winter, overcast, low-sun]
defaults:
  vehicle: quadrotor
  pose: flow
  model_path: out/model/depth.yml
conditions:
  - name: base
    label: defaults
    perception: monocular
    predictions: multiple
    settings: {world.generator.density_per_m2: 0.0277778}
  - name: r06
    label: radius 0.6
    perception: monocular
    predictions: multiple
    settings: {world.generator.density_per_m2: 0.0277778, planning.planner.vehicle_radius_m: 0.6}
  - name: tau3
    label: memory 3 s
    perception: monocular
    predictions: multiple
    settings: {world.generator.density_per_m2: 0.0277778, planning.memory.tau_s: 3.0}
  - name: ff0
    label: no flat field
    perception: monocular
    predictions: multiple
    settings: {world.generator.density_per_m2: 0.0277778, odometry.flow.flat_field_sigma_px: 0}
  - name: gt
    label: true depth
    perception: groundtruth-depth
    settings: {world.generator.density_per_m2: 0.0277778}
  - name: blind
    label: blind
    perception: blind
    settings: {world.generator.density_per_m2: 0.0277778}
comparisons:
  - {a: r06, b: base}
  - {a: tau3, b: base}
  - {a: ff0, b: base}
  - {a: base, b: gt}
  - {a: base, b: blind}
