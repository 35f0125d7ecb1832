# thicket defaults for perception, written by `thicket config dump --yaml --section perception`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
perception:
  patch_grid:
    patch_px: 16  # side of a square patch (divides the image size) [px] (>= 4, <= 256)
  flow:
    method: "farneback"  # dense flow backend (one of farneback|dis)
    pyr_scale: 0.5  # Farneback: scale between pyramid levels (>= 0.1, <= 0.9)
    levels: 3  # Farneback: pyramid levels (>= 1, <= 8)
    window_px: 15  # Farneback: averaging window [px] (>= 3, <= 101)
    iterations: 3  # Farneback: iterations per level (>= 1, <= 20)
    poly_n: 5  # Farneback: polynomial expansion neighbourhood [px] (>= 5, <= 7)
    poly_sigma: 1.2  # Farneback: polynomial expansion sigma [px] (>= 0.5, <= 3)
    dis_preset: "medium"  # DIS: speed preset (one of ultrafast|fast|medium)
