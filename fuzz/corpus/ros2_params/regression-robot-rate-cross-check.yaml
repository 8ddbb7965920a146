/**:
  ros__parameters:
    ee_source: tf
    ee_frame: tool0
    intent:
      method: fusion-lstm
@shaping.max_force_n:=3.0
@robot/rate_hz:=5000
