# thicket defaults for stack, written by `thicket config dump --yaml --section stack`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
stack:
  perception_rate_hz: 5  # front frames (or depth frames, point sets) turned into obstacle points per second [Hz] (>= 1, <= 60)
  max_pair_gap_s: 0.1  # monocular: the frame before (for optical flow) is at most this much older [s] (> 0, <= 1)
  altitude:
    enabled: true  # hold the height above the ground (false: no vertical command, a ground vehicle)
    height_m: 1.5  # height above the ground held, on the sonar height [m] (>= 0.3, <= 50)
    gain_1_s: 1.5  # climb rate per m of height error [1/s] (>= 0, <= 20)
    max_rate_m_s: 1  # bound of the climb rate [m/s] (> 0, <= 10)
  safety:
    slow_after_s: 0.6  # perception or an ok pose older than this: the command slows down [s] (> 0, <= 60)
    hold_after_s: 2  # perception or an ok pose older than this: the command holds (hover, no yaw) [s] (> 0, <= 600)
    slow_factor: 0.5  # horizontal command scale while slowing (>= 0, <= 1)
  homing:
    commit_above_deg: 100  # heading error from the goal above this: the turn side is kept (the shorter way) [deg] (>= 0, <= 180)
    release_below_deg: 30  # ... until the heading error is back under this [deg] (>= 0, <= 180)
    dead_end_after_s: 3  # every trajectory in collision this long: a dead end, back off along the path flown [s] (>= 0.2, <= 600)
    back_off_m: 2  # how far to back off [m] (>= 0.1, <= 50)
    back_off_speed_m_s: 0.5  # backing-off speed (no turning) [m/s] (> 0, <= 5)
