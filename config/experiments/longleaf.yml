# The paper's comparison (sec. "Experiments") through a real measured forest: the longleaf
# pine stem map (Platt, Evans, Rathbun 1988; 584 trees on 200 x 200 m, about one tree per
# 68 m^2), crossed again and again. ${THICKET_DATA_DIR} is the environment's, else the
# build's data folder (CMake option THICKET_DATA_DIR, by default ../shared/data beside the
# repository). 5 seeds x 250 m per condition at 2 m/s.
# In the clean world, with its model (make model PROFILE=clean):
#   thicket experiment --plan config/experiments/longleaf.yml --out out/experiments/longleaf
name: longleaf
description: >-
  Whole system through the longleaf pine stem map, multiple against single predictions,
  ground-truth depth as the ceiling; 2 m/s, 5 seeds x 250 m per condition.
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
seeds: 5
illuminations: [summer, winter, overcast, low-sun]  # in turn over the seeds
defaults:
  model_path: out/model/depth_clean.yml
  vehicle: quadrotor
  pose: flow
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
