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
  stereo:
    num_disparities: 0  # disparity search range, a multiple of 16 (0: the calibration's ndisp rounded up) [px] (>= 0, <= 1024)
    min_disparity_px: 0  # smallest disparity searched [px] (>= -1024, <= 1024)
    block_size_px: 3  # side of the matched block (odd) [px] (>= 1, <= 11)
    p1: 8  # SGM penalty of a 1 px disparity step, per channel and block pixel (>= 0, <= 1000)
    p2: 32  # SGM penalty of a larger disparity step, per channel and block pixel (> p1) (> 0, <= 4000)
    uniqueness_pct: 15  # margin by which the best cost must beat the second best [%] (>= 0, <= 100)
    speckle_window_px: 100  # blobs of at most this area are removed as speckles (0: off) [px] (>= 0)
    speckle_range: 2  # largest disparity step inside one speckle blob [px] (>= 0, <= 64)
    disp12_max_diff: 1  # left-right check: largest left/right disparity difference (OpenCV raises 0 to 1) [px] (>= 0)
    pre_filter_cap: 15  # clip of the x-derivative prefilter (OpenCV raises lower values to 15) (>= 1, <= 63)
    mode: "3way"  # SGM variant: sgbm (5 paths), hh (8 paths, full image), 3way, hh4 (one of sgbm|hh|3way|hh4)
    grey: false  # match grey images instead of colour
    reject_range_ends: true  # a best match at either end of the search range is unknown
    pad_left: true  # pad the images on the left so that the leftmost columns get disparities
