# thicket world file: the stems of one forest; branches and foliage grow again from
# (seed, id). Stems are [id, x_m, y_m, dbh_m, height_m].
format: 1
seed: 1
source: "stem map plot.csv"
extent_m: [1, -3, 9, 9]
ground:
  undulation_m: 0  # amplitude of the ground's undulation (0: flat) [m] (>= 0, <= 5)
  wavelength_m: 30  # wavelength of the undulation [m] (>= 5)
tree_shape:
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
stems:
  - [1, 1, 2, 0.3, 12]
  - [2, 5.5, -3, 0.25, 15.9843627]
  - [3, 9, 9, 0.4, 20]
