# thicket defaults for render, written by `thicket config dump --yaml --section render`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
render:
  illumination: "summer"  # illumination preset (one of summer|winter|overcast|low-sun)
  max_range_m: 60  # farther surfaces render as sky [m] (>= 1)
  tile_px: 16  # side of the screen tiles used for culling [px] (>= 4, <= 128)
  ground_image: ""  # external ground texture image ("": procedural)
  ground_image_gsd_m: 0.1  # ground sample distance of ground_image [m/px] (>= 0.001, <= 100)
  stereo_baseline_m: 0.12  # baseline of the stereo pair [m] (>= 0.01, <= 2)
  texture_seed: 7  # seed of the procedural textures (>= 0)
  front_camera:
    width_px: 320  # image width [px] (>= 8, <= 8192)
    height_px: 240  # image height [px] (>= 8, <= 8192)
    hfov_deg: 75  # horizontal field of view [deg] (>= 1, <= 170)
    mount_xyz_m: [0.1, 0, 0]  # camera centre in the body frame (x, y, z) [m] (3 values)
    mount_yaw_deg: 0  # optical axis yaw from body forward [deg]
    mount_pitch_deg: 0  # optical axis pitch, positive down (90 looks straight down) [deg] (>= -90, <= 90)
    mount_roll_deg: 0  # roll about the optical axis [deg]
  down_camera:
    width_px: 320  # image width [px] (>= 8, <= 8192)
    height_px: 240  # image height [px] (>= 8, <= 8192)
    hfov_deg: 75  # horizontal field of view [deg] (>= 1, <= 170)
    mount_xyz_m: [0, 0, -0.05]  # camera centre in the body frame (x, y, z) [m] (3 values)
    mount_yaw_deg: 0  # optical axis yaw from body forward [deg]
    mount_pitch_deg: 90  # optical axis pitch, positive down (90 looks straight down) [deg] (>= -90, <= 90)
    mount_roll_deg: 0  # roll about the optical axis [deg]
