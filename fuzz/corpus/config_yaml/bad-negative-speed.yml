control:
  pursuit:
    max_speed_m_s: -1
