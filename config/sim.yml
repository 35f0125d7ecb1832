# thicket defaults for sim, written by `thicket config dump --yaml --section sim`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
sim:
  imu:
    rate_hz: 500  # sample rate; sets the per-sample white-noise sigma [Hz] (> 0, <= 1000)
    gyro_noise_density_rad_s_sqrt_hz: 0.000187  # gyroscope white-noise density [rad/s/sqrt(Hz)] (>= 0)
    gyro_bias_random_walk_rad_s2_sqrt_hz: 2.66e-05  # gyroscope bias random-walk density [rad/s^2/sqrt(Hz)] (>= 0)
    accel_noise_density_m_s2_sqrt_hz: 0.00186  # accelerometer white-noise density [m/s^2/sqrt(Hz)] (>= 0)
    accel_bias_random_walk_m_s3_sqrt_hz: 0.000433  # accelerometer bias random-walk density [m/s^3/sqrt(Hz)] (>= 0)
    gyro_initial_bias_sigma_rad_s: 0.005  # std dev of each gyroscope bias at start [rad/s] (>= 0)
    accel_initial_bias_sigma_m_s2: 0.05  # std dev of each accelerometer bias at start [m/s^2] (>= 0)
    gravity_m_s2: 9.81  # magnitude of gravity along world -z [m/s^2] (> 0, <= 20)
  sonar:
    rate_hz: 20  # reading rate [Hz] (> 0, <= 200)
    max_range_m: 6  # farther ground gives an invalid reading [m] (> 0)
    min_range_m: 0.15  # dead zone: nearer ground reads this value [m] (>= 0)
    noise_sigma_m: 0.01  # std dev of the range noise [m] (>= 0)
  quadrotor:
    mass_kg: 1.5  # vehicle mass [kg] (> 0)
    max_thrust_to_weight: 2  # maximum thrust over m g (> 1, <= 10)
    max_tilt_deg: 30  # maximum tilt of the thrust axis [deg] (> 0, <= 80)
    linear_drag_1_s: 0.3  # drag force per kg per m/s of airspeed [1/s] (>= 0)
    velocity_gain_1_s: 2  # velocity loop gain [1/s] (> 0)
    attitude_tau_s: 0.1  # time constant of the attitude lag [s] (> 0)
    max_yaw_rate_rad_s: 1.5  # yaw rate limit [rad/s] (> 0)
    max_speed_m_s: 5  # velocity set-point norm limit [m/s] (> 0)
    gust_sigma_m_s: 0.5  # stationary std dev of each wind velocity component (0: calm) [m/s] (>= 0)
    gust_correlation_s: 2  # ou: correlation time of the wind [s] (> 0)
    gust_model: "dryden"  # gusts: ou (a velocity per world axis) or dryden (MIL-F-8785C turbulence, sim/wind.h) (one of ou|dryden)
    gust_length_m: 23  # dryden: scale length of the longitudinal (world x) and lateral gusts [m] (>= 0.1, <= 1000)
    gust_vertical_length_m: 3  # dryden: scale length of the vertical gusts [m] (>= 0.1, <= 1000)
    mean_wind_m_s: [0, 1, 0]  # mean wind in the world frame (x, y, z) [m/s] (3 values)
    gravity_m_s2: 9.81  # magnitude of gravity along world -z [m/s^2] (> 0, <= 20)
    integration_step_s: 0.002  # internal integration step [s] (> 0, <= 0.02)
  rover:
    track_width_m: 0.5  # distance between left and right wheels [m] (> 0)
    wheel_radius_m: 0.1  # wheel radius [m] (> 0)
    body_height_m: 0.15  # body origin above the ground [m] (>= 0)
    max_speed_m_s: 1  # forward speed limit [m/s] (> 0)
    max_yaw_rate_rad_s: 1  # yaw rate limit [rad/s] (> 0)
    speed_tau_s: 0.2  # time constant of the wheel speeds [s] (>= 0)
    longitudinal_slip: 0  # fraction of wheel surface speed lost to slip (>= 0, < 1)
    track_expansion: 1  # ICR expansion factor: effective over real track width (1: no skid) (>= 1, <= 5)
    lateral_slip_m_per_sqrt_m: 0  # std dev of sideways slip per sqrt of distance travelled [m/sqrt(m)] (>= 0)
    follow_ground_normal: true  # roll and pitch follow the ground normal (false: stay level)
  training_flight:
    speed_min_m_s: 1  # slowest forward speed of a flight [m/s] (> 0)
    speed_max_m_s: 2.5  # fastest forward speed of a flight [m/s] (> 0)
    height_min_m: 1  # lowest flight height above the ground [m] (>= 0.2)
    height_max_m: 2  # highest flight height above the ground [m] (>= 0.2)
    camera_rate_hz: 30  # front camera rate (pair spacing in time) [Hz] (>= 1)
    frame_spacing_m: 1.5  # distance flown between saved pairs [m] (>= 0.1)
    clearance_m: 0.6  # no saved pose is nearer to a tree [m] (>= 0)
    avoid_radius_m: 3  # trees nearer than this push away [m] (>= 0.5)
    wander_rate_dps: 25  # std dev of the random heading rate [deg/s] (>= 0)
    max_pitch_deg: 8  # nose-down tilt at the fastest speed [deg] (>= 0, <= 30)
    max_roll_deg: 5  # roll jitter amplitude [deg] (>= 0, <= 30)
  dataset:
    frames_per_world: 40  # frame pairs rendered in one forest (>= 1)
    world_length_m: 80  # forest extent along x [m] (>= 10)
    world_width_m: 30  # forest extent along y [m] (>= 10)
    densities_per_m2: [0.027777777777777776, 0.006944444444444444]  # tree densities cycled over the forests [1/m^2]
    illuminations: "summer,winter,overcast,low-sun"  # comma list of illumination presets cycled over the forests
    tree_training_frames: 150  # frames whose class masks train the tree classifier (>= 1)
    tree_training_seed: 5  # seed of the tree classifier's pixel sampling
  flight:
    distance_m: 1000  # the flight ends when its progress along the goal direction reaches this [m] (> 0, <= 1e+07)
    lost_after_s: 30  # no new progress toward the goal for this long: lost, the pilot brings it back (an intervention of class lost) [s] (>= 1, <= 3600)
    control_rate_hz: 50  # flight stack and vehicle step rate [Hz] (>= 5, <= 1000)
    airframe_radius_m: 0.3  # a sphere this big touching a tree is a collision [m] (>= 0.05)
    reset_back_m: 3  # after a collision with nothing clear ahead, back along the path this far [m] (>= 0.5)
    pass_max_m: 15  # after a collision the pilot carries the vehicle at most this far past the obstacle [m] (>= 0)
    pass_clearance_m: 0.5  # ... to the first point where the airframe clears every tree by this [m] (>= 0)
    timeout_factor: 6  # give up after distance / speed times this (>= 1)
    crossing_margin_m: 8  # bounded forests: crossings start and end this far outside (more than the planner's trajectories, so that a tree at the edge is seen in time) [m] (>= 0)
  faults:
    front_dropped:
      rate_per_min: 0  # bursts per minute in which front frames lost (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    front_black:
      rate_per_min: 0  # bursts per minute in which front frames black (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    down_blank:
      rate_per_min: 0  # bursts per minute in which downward frames black (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    down_saturated:
      rate_per_min: 0  # bursts per minute in which downward frames white (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    sonar_spike:
      rate_per_min: 0  # bursts per minute in which sonar readings spike_m off (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    sonar_dropout:
      rate_per_min: 0  # bursts per minute in which sonar readings invalid (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    imu_bias_step:
      rate_per_min: 0  # bursts per minute in which the gyro bias steps (and stays) (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    perception_stall:
      rate_per_min: 0  # bursts per minute in which no perception input reaches the stack (0: never) [1/min] (>= 0, <= 600)
      burst_s: 1  # length of a burst [s] (>= 0.001, <= 3600)
    sonar_spike_m: 3  # size of a sonar spike (sign drawn) [m] (>= 0, <= 100)
    imu_bias_step_rad_s: 0.02  # size of a gyro bias step on each axis (sign drawn) [rad/s] (>= 0, <= 10)
  latency:
    compute_slowdown: 0  # perception's measured thread CPU time times this is its compute time in the flight's time (a slower target computer; 0: none; not reproducible when > 0) (>= 0, <= 100)
    compute_fixed_s: 0.05  # a fixed compute time of each perceived frame, added (the paper's depth ran on a base station: docs/results.md, "The realistic world") [s] (>= 0, <= 10)
    transport_s: 0.05  # the frame's trip to the perception computer and the points' back [s] (>= 0, <= 10)
  encounters:
    encounter_distance_m: 2  # passing this near a trunk's surface encounters the tree [m] (> 0)
    large_dbh_m: 0.25  # trees at least this thick count as large [m] (>= 0)
  known_obstacles:
    max_range_m: 10  # obstacles farther than this are not seen [m] (>= 0.5)
    stride_px: 8  # one ray every stride_px pixels in u and v [px] (>= 1, <= 64)
  sensor_rig:
    camera_rate_hz: 20  # downward frames rendered per second [Hz] (> 0, <= 500)
    gyro_calibration_s: 2  # time at rest before the start over which the gyro bias is calibrated (0: none) [s] (>= 0, <= 60)
  failures:
    view_window_s: 2  # a collision is narrow_fov when the point hit was not in the front camera's view in this long before [s] (> 0, <= 60)
    view_range_m: 10  # farther from the front camera does not count as in view [m] (> 0)
    large_dbh_m: 0.25  # trunks at least this thick are large trees (keep equal to sim.encounters.large_dbh_m) [m] (>= 0)
