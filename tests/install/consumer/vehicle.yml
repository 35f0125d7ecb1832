# A vehicle's flight stack configuration (stack::load_vehicle_config): only the keys that
# differ from the defaults (thicket config dump lists them all).
stack:
  perception_rate_hz: 5
  altitude:
    enabled: false  # this stand-in keeps its height itself
planning:
  library:
    select: 78
  planner:
    replan_period_s: 0.2
