# In-flight faults (sim.faults.*): the whole system (multiple predictions, flow pose) in high
# clutter, without faults and under each fault alone, then all together, each against the
# fault-free flights paired over the seeds; true depth and blind, fault-free, beside them.
# 8 seeds x 250 m per condition; 10 km with --seeds 40.
# In the clean world, with its model (make model PROFILE=clean):
#   thicket experiment --plan config/experiments/faults.yml --out out/experiments/faults
name: faults
description: >-
  Whole system in high clutter without faults, under each in-flight fault alone and under all
  of them; 8 seeds x 250 m per condition.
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
  - {name: none, label: no fault}
  # The ceiling (true depth, no fault) and the floor (perception off) beside them.
  - {name: true-depth, label: true depth (no fault), perception: groundtruth-depth, predictions: single}
  - {name: blind, label: blind (no fault), perception: blind, predictions: single}
  - {name: front-dropped, label: front frames lost (4/min x 2 s), settings: {sim.faults.front_dropped.rate_per_min: 4, sim.faults.front_dropped.burst_s: 2}}
  - {name: front-black, label: front frames black (4/min x 2 s), settings: {sim.faults.front_black.rate_per_min: 4, sim.faults.front_black.burst_s: 2}}
  - {name: down-blank, label: downward frames black (4/min x 1 s), settings: {sim.faults.down_blank.rate_per_min: 4, sim.faults.down_blank.burst_s: 1}}
  - {name: down-saturated, label: downward frames white (4/min x 1 s), settings: {sim.faults.down_saturated.rate_per_min: 4, sim.faults.down_saturated.burst_s: 1}}
  - {name: sonar-spike, label: sonar spikes of 3 m (12/min x 0.2 s), settings: {sim.faults.sonar_spike.rate_per_min: 12, sim.faults.sonar_spike.burst_s: 0.2}}
  - {name: sonar-dropout, label: sonar invalid (4/min x 1 s), settings: {sim.faults.sonar_dropout.rate_per_min: 4, sim.faults.sonar_dropout.burst_s: 1}}
  - {name: imu-bias-step, label: gyro bias steps of 0.02 rad/s (1/min), settings: {sim.faults.imu_bias_step.rate_per_min: 1}}
  - {name: perception-stall, label: perception stalls (2/min x 3 s), settings: {sim.faults.perception_stall.rate_per_min: 2, sim.faults.perception_stall.burst_s: 3}}
  - name: all
    label: all of them
    settings:
      sim.faults.front_dropped.rate_per_min: 4
      sim.faults.front_dropped.burst_s: 2
      sim.faults.front_black.rate_per_min: 4
      sim.faults.front_black.burst_s: 2
      sim.faults.down_blank.rate_per_min: 4
      sim.faults.down_saturated.rate_per_min: 4
      sim.faults.sonar_spike.rate_per_min: 12
      sim.faults.sonar_spike.burst_s: 0.2
      sim.faults.sonar_dropout.rate_per_min: 4
      sim.faults.imu_bias_step.rate_per_min: 1
      sim.faults.perception_stall.rate_per_min: 2
      sim.faults.perception_stall.burst_s: 3
# Each fault against the fault-free flights, paired over the seeds (table.md: exact test).
comparisons:
  - {a: none, b: blind}
  - {a: front-dropped, b: none}
  - {a: front-black, b: none}
  - {a: down-blank, b: none}
  - {a: down-saturated, b: none}
  - {a: sonar-spike, b: none}
  - {a: sonar-dropout, b: none}
  - {a: imu-bias-step, b: none}
  - {a: perception-stall, b: none}
  - {a: all, b: none}
