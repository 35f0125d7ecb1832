# thicket defaults for control, written by `thicket config dump --yaml --section control`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
control:
  pursuit:
    lookahead_m: 1  # waypoint distance along the path ahead of the closest point (larger: smoother) [m] (> 0)
    kp_1_s: 2.5  # proportional gain: velocity per m of waypoint error [1/s] (> 0)
    kd_s: 0.1  # derivative gain on the waypoint error [s] (>= 0)
    max_speed_m_s: 2  # bound of the horizontal velocity set-point [m/s] (>= 0.05, <= 30)
    max_climb_rate_m_s: 1  # bound of the vertical velocity set-point [m/s] (>= 0)
    yaw_kp_1_s: 2  # yaw rate per rad of heading error [1/s] (>= 0)
    max_yaw_rate_rad_s: 1.5  # bound of the yaw rate [rad/s] (>= 0)
    on_blocked: "turn_in_place"  # when every trajectory is in collision: hover (stop) or turn_in_place (one of hover|turn_in_place)
    turn_in_place_rate_rad_s: 0.8  # yaw rate of turn_in_place [rad/s] (>= 0)
