# The clean world, the defaults before issue 14 made them realistic: a perfect camera, no
# perception latency, calm air. Fly it with its model (make model PROFILE=clean):
#   thicket --config config/worlds/clean.yml fly --scenario whole-system \
#     --model out/model/depth_clean.yml --out flight_clean/
# The plans of the clean world (config/experiments/paper.yml, ...) set the same keys.
render:
  camera:
    profile: clean
sim:
  latency:
    compute_fixed_s: 0
    transport_s: 0
  quadrotor:
    gust_model: ou
    gust_sigma_m_s: 0
    mean_wind_m_s: [0, 0, 0]
