world:
  generator:
    density_per_m2: 0.02
control:
  pursuit:
    max_speed_m_s: 2.5
odometry:
  flow:
    grid_cols: 6
#set sim.flight.distance_m=50
#set planning.planner.replan_period_s=0.2
