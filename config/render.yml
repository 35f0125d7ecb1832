# thicket defaults for render, written by `thicket config dump --yaml --section render`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
render:
  illumination: "summer"  # illumination preset (one of summer|winter|overcast|low-sun)
  max_range_m: 60  # farther surfaces render as sky [m] (>= 1)
  tile_px: 16  # side of the screen tiles used for culling [px] (>= 4, <= 128)
  ground_image: ""  # external ground texture image ("": procedural)
  ground_image_gsd_m: 0.1  # ground sample distance of ground_image [m/px] (>= 0.001, <= 100)
  ground_image_modulation: true  # ground_image times the procedural ground's slow brightness modulation (74.6 m period), which hides the tile's repetition (false: the image's own pixels)
  stereo_baseline_m: 0.12  # baseline of the stereo pair [m] (>= 0.01, <= 2)
  texture_seed: 7  # seed of the procedural textures (>= 0)
  appearance:
    vary: false  # draw each forest's bark, foliage and ground colours, texture scales and haze from its seed (false: the illumination preset's for every forest)
    colour_spread: 0.25  # log brightness of each colour is the preset's plus U(-s, s) (>= 0, <= 1)
    hue_spread: 0.12  # ... and each channel's, on top: U(-s, s) (>= 0, <= 1)
    texture_scale_spread: 0.4  # bark and leaf texture scales are exp(U(-s, s)) (>= 0, <= 1.5)
    haze_spread: 0.5  # haze distance is the preset's times exp(U(-s, s)) (>= 0, <= 1.5)
  camera:
    profile: "realistic"  # clean: the rendered pixels as they are; realistic: blur, vignetting, automatic exposure, noise and JPEG as below (one of clean|realistic)
    exposure_s: 0.008  # exposure time; the motion during it blurs [s] (>= 0, <= 0.1)
    blur_samples: 4  # views averaged over the exposure (1: no blur) (>= 1, <= 16)
    vignetting: 0.3  # share of brightness lost in the image corners (cos^4 shape) (>= 0, <= 0.9)
    target_grey: 110  # automatic exposure brings the mean grey to this [DN] (>= 10, <= 245)
    min_gain: 0.5  # least automatic exposure gain (>= 0.05, <= 1)
    max_gain: 8  # largest automatic exposure gain (>= 1, <= 64)
    electrons_per_dn: 60  # photo-electrons per grey level at unit gain (shot noise) [e/DN] (>= 1, <= 100000)
    read_noise_dn: 1.5  # read noise sigma at unit gain [DN] (>= 0, <= 20)
    jpeg_quality: 80  # JPEG quality of the stream (0: none) (>= 0, <= 100)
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
