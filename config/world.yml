# thicket defaults for world, written by `thicket config dump --yaml --section world`.
# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.
world:
  generator:
    density_per_m2: 0.027777777777777776  # trees per square metre (1/36 high clutter, 1/144 low) [1/m^2] (> 0, <= 1)
    min_gap_m: 0.4  # free space kept between two trunks [m] (>= 0)
    thin_share: 0.35  # share of thin trees (>= 0, <= 1)
    thin_dbh_min_m: 0.06  # smallest diameter of a thin tree [m] (>= 0.01)
    thin_dbh_max_m: 0.18  # largest diameter of a thin tree [m] (>= 0.01)
    large_dbh_median_m: 0.35  # median diameter of the other trees (log-normal) [m] (>= 0.05)
    large_dbh_sigma: 0.35  # standard deviation of log(diameter) (>= 0, <= 1.5)
    dbh_max_m: 1  # no diameter exceeds this [m] (>= 0.05, <= 3)
    tile_m: 8  # side of the lazily generated tiles [m] (>= 2, <= 100)
  tree:
    height_base_m: 4  # allometry: height of the thinnest tree [m] (>= 1)
    height_scale_m: 20  # allometry: height gained by thick trees [m] (>= 0)
    height_jitter: 0.15  # relative random spread of tree height (>= 0, <= 0.5)
    lean_max_deg: 4  # largest lean of a trunk from vertical [deg] (>= 0, <= 20)
    crown_base_fraction: 0.55  # share of the height where the crown starts (>= 0.2, <= 0.95)
    crown_radius_per_m: 0.15  # crown sphere radius per metre of tree height [m/m] (>= 0, <= 0.5)
    crown_spheres: 3  # spheres that make up a crown (>= 0, <= 8)
    branches_max: 6  # branches per tree, uniform in [0, max] (>= 0, <= 20)
    branch_low_share: 0.5  # share of branches at flight height (0.8 to 3 m) (>= 0, <= 1)
    branch_length_m: 1.6  # mean branch length [m] (>= 0.1, <= 5)
    branch_radius_m: 0.025  # branch radius [m] (>= 0.005, <= 0.2)
    low_leaves_chance: 0.3  # chance of a leaf cluster on the trunk at flight height (>= 0, <= 1)
    bush_chance: 0.15  # chance of a bush beside a tree (>= 0, <= 1)
    bush_radius_m: 0.6  # mean bush radius [m] (>= 0.1, <= 3)
    conifer_share_min: 0  # each forest's share of conifers is uniform in [min, max], drawn from its seed (>= 0, <= 1)
    conifer_share_max: 0  # ... and this largest share (>= 0, <= 1)
    undergrowth_per_m2: 0  # saplings and bushes in the flight band per square metre (0: none) [1/m^2] (>= 0, <= 1)
    undergrowth_sapling_share: 0.5  # share of saplings (a thin stem and a leafy top) in the undergrowth; the rest are bushes (>= 0, <= 1)
    undergrowth_min_height_m: 1  # undergrowth tops are uniform in [min, max] [m] (>= 0.3, <= 5)
    undergrowth_max_height_m: 2.5  # ... and the tallest undergrowth [m] (>= 0.3, <= 5)
  ground:
    undulation_m: 0  # amplitude of the ground's undulation (0: flat) [m] (>= 0, <= 5)
    wavelength_m: 30  # wavelength of the undulation [m] (>= 5)
  streaming:
    window_m: 160  # side of the window of trees kept around the vehicle [m] (>= 20, <= 1000)
    margin_m: 60  # rebuild when the vehicle is this close to the edge [m] (>= 5)
  point_obstacles:
    radius_m: 0.05  # each point is a vertical cylinder of this radius, twice as tall [m] (> 0, <= 1)
    merge_m: 0.05  # points in one cube of this side are one (0: keep all) [m] (>= 0, <= 1)
    column_m: 0.5  # points in one ground-plane column of this side are one obstacle [m] (> 0, <= 10)
    min_z_m: 0.05  # points lower than this above the ground are dropped [m]
    cell_m: 0.5  # cell of the forest's spatial index [m] (>= 0.05, <= 10)
  stem_map:
    merge_within_m: 0.1  # stems this close are one multi-stem tree, basal areas added (0: same position only) [m] (>= 0, <= 2)
    strict: false  # refuse stems within merge_within_m of each other (file and line) instead of merging
