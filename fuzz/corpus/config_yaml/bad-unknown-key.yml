world:
  generatr:
    density_per_m2: 0.1
