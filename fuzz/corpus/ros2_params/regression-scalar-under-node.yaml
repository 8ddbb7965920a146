/**:
  ros__parameters
@shaping.mhaping.max_force_n:=3.0
@robot—çûãe_hz:=500J