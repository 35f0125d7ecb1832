# longleaf.yml in the realistic world (paper-realistic.yml gives its parts and sources): the
# realistic camera and its model (make run trains it, out/model/depth.yml), 100 ms of
# perception latency, the Dryden breeze. Every illumination in turn over the seeds. 5 seeds x
# 250 m per condition; 10 km with --seeds 40.
#   thicket experiment --plan config/experiments/longleaf-realistic.yml --out out/experiments/longleaf-real
name: longleaf-realistic
description: >-
  longleaf.yml in the realistic world (realistic camera and its model, 100 ms perception
  latency, Dryden breeze), every illumination; 5 seeds x 250 m per condition.
settings:
  sim.flight.distance_m: 250
  control.pursuit.max_speed_m_s: 2
  render.camera.profile: realistic
  sim.latency.compute_fixed_s: 0.05
  sim.latency.transport_s: 0.05
  sim.quadrotor.gust_model: dryden
  sim.quadrotor.gust_sigma_m_s: 0.5
  sim.quadrotor.mean_wind_m_s: [0, 1, 0]
seeds: 5
illuminations: [summer, winter, overcast, low-sun]  # in turn over the seeds
defaults:
  vehicle: quadrotor
  pose: flow
  model_path: out/model/depth.yml
  stem_map_path: ${THICKET_DATA_DIR}/stem-maps/longleaf.csv
conditions:
  - name: longleaf-multiple
    label: Longleaf, multiple
    perception: monocular
    predictions: multiple
  - name: longleaf-single
    label: Longleaf, single
    perception: monocular
    predictions: single
  - name: longleaf-groundtruth
    label: Longleaf, true depth
    perception: groundtruth-depth
  - name: longleaf-blind
    label: Longleaf, blind
    perception: blind   # the baseline: perception off, straight to the goal
# Interventions paired over the seeds both flew (table.md: exact conditional test, p-value).
comparisons:
  - {a: longleaf-multiple, b: longleaf-single}
  - {a: longleaf-multiple, b: longleaf-blind}
