# thicket defaults for experiment, written by `thicket config dump --yaml --section experiment`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
experiment:
  odometry_eval:
    height_m: 1.5  # flown paths: body height above the ground [m] (> 0)
    figure8_yaw_rate_deg_s: 17  # figure-8: sized so that the heading turns at most this fast [deg/s] (> 0, <= 360)
    wobble_deg: 1  # flown paths: roll wobble amplitude of the autopilot (pitch 0.8 of it) [deg] (>= 0, <= 30)
    wobble_hz: 1.5  # flown paths: roll wobble frequency (pitch 0.73 of it) [Hz] (>= 0)
    walk_height_m: 1  # walk: mean height of the carried vehicle [m] (> 0)
    walk_length_m: 8  # walk: length of the oval (major axis) [m] (> 0)
    walk_width_m: 5  # walk: width of the oval (minor axis) [m] (> 0)
    step_hz: 1.8  # walk: steps per second (bob; sway at half of it) [Hz] (>= 0)
    sway_m: 0.04  # walk: sideways sway amplitude [m] (>= 0)
    bob_m: 0.02  # walk: vertical bob amplitude [m] (>= 0)
    hand_tilt_deg: 3  # walk: roll sway of the hand (pitch 0.7 of it) [deg] (>= 0, <= 30)
