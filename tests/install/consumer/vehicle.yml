# A vehicle's flight stack configuration (stack::load_vehicle_config): only keys that differ
# from the defaults (thicket config dump lists them all).
stack:
  altitude:
    enabled: false  # this stand-in keeps its height itself
control:
  pursuit:
    max_speed_m_s: 1.5
