# The experiments of paper.yml in the realistic world of issue 14: a PlayStation Eye class
# camera (render.camera.profile: realistic, docs/camera.md; the model trained on its images),
# perception latency as on the paper's vehicle (frames streamed to a base station: 50 ms of
# transport and 50 ms of compute, fixed so that a run is reproducible), and a light breeze
# under the canopy (Dryden turbulence, sigma 0.5 m/s, 1 m/s across the goal direction). Every
# illumination in turn over the seeds. 8 seeds x 250 m per condition; 10 km with --seeds 40.
# These are the defaults since issue 14; the plan keeps them, so that its figures do not
# move with the defaults. Run from the repository's root (make run trains the realistic
# model, out/model/depth.yml):
#   thicket experiment --plan config/experiments/paper-realistic.yml --out out/experiments/real
name: paper-realistic
description: >-
  paper.yml in the realistic world (realistic camera and its model, 100 ms perception latency,
  Dryden breeze), every illumination; 8 seeds x 250 m per condition.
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
    perception: blind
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
comparisons:
  - {a: high-multiple, b: high-single}
  - {a: low-multiple, b: low-single}
  - {a: high-multiple, b: high-blind}
  - {a: low-multiple, b: low-blind}
