# Drive profiles of the ABB IRB 140 plant (format: docs/plant.md, "Drive file").
# Units: gear_ratio motor rad per joint rad; torque_constant N*m/A at the motor;
# rotor_inertia kg*m^2 at the motor (reflected: gear_ratio^2 * rotor_inertia at the joint);
# viscous N*m*s/rad and coulomb N*m at the joint; coulomb_velocity rad/s (tanh smoothing);
# current_limit A (0 = none); current_time_constant s (0 = instantaneous);
# encoder_counts per motor revolution; current_lsb A (0 = none); current_noise A rms.
# The CiA 402 drives' own keys (plant_ode/plant_axis.h; the old drive protocol ignores them):
# rated_torque N*m at the motor (0x6076: torques on the bus are per mille of it; the INTEGER16
# range +-32.767 x rated covers tau_max / gear_ratio, and the LSB rated/1000 is 1e-4 of axes
# 1-3's 150 N*m and 3e-5 of the wrist's 8.6 N*m in the ideal profile, below the controllers'
# tracking errors); position_gain 1/s (CSP: P position loop); velocity_gain N*m*s/rad at the
# joint and velocity_integral_time s (PI velocity loop, CSP and CSV); loop_rate Hz (the drive's
# position/velocity loops, default 8000; lib drive_loop.h). Ideal profile: K_v*T/J about 0.2 at
# 1 kHz for each joint's smallest inertia, T_i = 4/bandwidth. Realistic profile: derived by
# loop shaping from the identified model (docs/controllers.md, "Drive loops") with
#   scripts/identify.sh build && build/tools/irb140-drive-gains --model build/identify/identified.yaml
# (phase margin 55 deg at each joint's smallest workspace inertia, position loop 4x below the
# velocity loop at the largest).
# ABB publishes none of these: the realistic values are chosen for an IRB 140-class arm and
# argued in docs/plant.md (PUMA 560 consensus parameters, servo-motor catalogue ranges).
format: irb140-drives/1
profiles:
  ideal:
    description: the thesis model - no friction, no rotor inertia, torque = command
    # wrist torque constants 0.01 N*m/A: the protocol's 0.1 mA step is then 1 uN*m, fine enough
    # for the wrist's tiny inertias; axes 1-3 keep 1 N*m/A (up to 150 A = 150 N*m)
    joints:
      - {gear_ratio: 1, torque_constant: 1, encoder_counts: 16777216,
         rated_torque: 10, position_gain: 50, velocity_gain: 300, velocity_integral_time: 0.02}
      - {gear_ratio: 1, torque_constant: 1, encoder_counts: 16777216,
         rated_torque: 10, position_gain: 50, velocity_gain: 400, velocity_integral_time: 0.02}
      - {gear_ratio: 1, torque_constant: 1, encoder_counts: 16777216,
         rated_torque: 10, position_gain: 50, velocity_gain: 100, velocity_integral_time: 0.02}
      - {gear_ratio: 1, torque_constant: 0.01, encoder_counts: 16777216,
         rated_torque: 0.3, position_gain: 50, velocity_gain: 3, velocity_integral_time: 0.02}
      - {gear_ratio: 1, torque_constant: 0.01, encoder_counts: 16777216,
         rated_torque: 0.3, position_gain: 50, velocity_gain: 0.5, velocity_integral_time: 0.02}
      - {gear_ratio: 1, torque_constant: 0.01, encoder_counts: 16777216,
         rated_torque: 0.15, position_gain: 50, velocity_gain: 0.002, velocity_integral_time: 0.02}
  realistic:
    description: plausible IRB 140-class drives (see docs/plant.md for sources and reasoning)
    joints:
      - {gear_ratio: 118, torque_constant: 0.43, rotor_inertia: 1.2e-4, viscous: 6.0, coulomb: 9.0,
         coulomb_velocity: 0.005, current_limit: 5.5, current_time_constant: 2.0e-4,
         encoder_counts: 131072, current_lsb: 0.005, current_noise: 0.010,
         rated_torque: 1, position_gain: 146.2, velocity_gain: 5617, velocity_integral_time: 0.006841}
      - {gear_ratio: 118, torque_constant: 0.43, rotor_inertia: 1.2e-4, viscous: 6.0, coulomb: 10.0,
         coulomb_velocity: 0.005, current_limit: 5.5, current_time_constant: 2.0e-4,
         encoder_counts: 131072, current_lsb: 0.005, current_noise: 0.010,
         rated_torque: 1, position_gain: 297.2, velocity_gain: 8138, velocity_integral_time: 0.003365}
      - {gear_ratio: 110, torque_constant: 0.32, rotor_inertia: 6.0e-5, viscous: 3.5, coulomb: 6.0,
         coulomb_velocity: 0.005, current_limit: 7.0, current_time_constant: 2.0e-4,
         encoder_counts: 131072, current_lsb: 0.005, current_noise: 0.010,
         rated_torque: 1, position_gain: 354.9, velocity_gain: 1924, velocity_integral_time: 0.002818}
      - {gear_ratio: 80, torque_constant: 0.12, rotor_inertia: 1.2e-5, viscous: 0.40, coulomb: 0.50,
         coulomb_velocity: 0.005, current_limit: 1.5, current_time_constant: 1.5e-4,
         encoder_counts: 131072, current_lsb: 0.001, current_noise: 0.003,
         rated_torque: 0.1, position_gain: 434.2, velocity_gain: 145.6, velocity_integral_time: 0.002303}
      - {gear_ratio: 81, torque_constant: 0.12, rotor_inertia: 1.2e-5, viscous: 0.40, coulomb: 0.50,
         coulomb_velocity: 0.005, current_limit: 1.5, current_time_constant: 1.5e-4,
         encoder_counts: 131072, current_lsb: 0.001, current_noise: 0.003,
         rated_torque: 0.1, position_gain: 436.7, velocity_gain: 144.3, velocity_integral_time: 0.00229}
      - {gear_ratio: 50, torque_constant: 0.12, rotor_inertia: 8.0e-6, viscous: 0.15, coulomb: 0.25,
         coulomb_velocity: 0.005, current_limit: 1.0, current_time_constant: 1.5e-4,
         encoder_counts: 131072, current_lsb: 0.001, current_noise: 0.003,
         rated_torque: 0.1, position_gain: 437.3, velocity_gain: 35.69, velocity_integral_time: 0.002287}
  # The realistic drives with their loops tuned 4x softer (position and velocity gains / 4,
  # velocity integral time x 4), as a conservatively tuned drive is: their stiffness no longer
  # hides what the torque feed-forward leaves out (docs/results.md, "Drive loops in CSP").
  realistic-soft:
    description: the realistic drives, loops 4x softer
    joints:
      - {gear_ratio: 118, torque_constant: 0.43, rotor_inertia: 1.2e-4, viscous: 6.0, coulomb: 9.0,
         coulomb_velocity: 0.005, current_limit: 5.5, current_time_constant: 2.0e-4,
         encoder_counts: 131072, current_lsb: 0.005, current_noise: 0.010,
         rated_torque: 1, position_gain: 36.55, velocity_gain: 1404.25, velocity_integral_time: 0.027364}
      - {gear_ratio: 118, torque_constant: 0.43, rotor_inertia: 1.2e-4, viscous: 6.0, coulomb: 10.0,
         coulomb_velocity: 0.005, current_limit: 5.5, current_time_constant: 2.0e-4,
         encoder_counts: 131072, current_lsb: 0.005, current_noise: 0.010,
         rated_torque: 1, position_gain: 74.3, velocity_gain: 2034.5, velocity_integral_time: 0.01346}
      - {gear_ratio: 110, torque_constant: 0.32, rotor_inertia: 6.0e-5, viscous: 3.5, coulomb: 6.0,
         coulomb_velocity: 0.005, current_limit: 7.0, current_time_constant: 2.0e-4,
         encoder_counts: 131072, current_lsb: 0.005, current_noise: 0.010,
         rated_torque: 1, position_gain: 88.725, velocity_gain: 481, velocity_integral_time: 0.011272}
      - {gear_ratio: 80, torque_constant: 0.12, rotor_inertia: 1.2e-5, viscous: 0.40, coulomb: 0.50,
         coulomb_velocity: 0.005, current_limit: 1.5, current_time_constant: 1.5e-4,
         encoder_counts: 131072, current_lsb: 0.001, current_noise: 0.003,
         rated_torque: 0.1, position_gain: 108.55, velocity_gain: 36.4, velocity_integral_time: 0.009212}
      - {gear_ratio: 81, torque_constant: 0.12, rotor_inertia: 1.2e-5, viscous: 0.40, coulomb: 0.50,
         coulomb_velocity: 0.005, current_limit: 1.5, current_time_constant: 1.5e-4,
         encoder_counts: 131072, current_lsb: 0.001, current_noise: 0.003,
         rated_torque: 0.1, position_gain: 109.175, velocity_gain: 36.075, velocity_integral_time: 0.00916}
      - {gear_ratio: 50, torque_constant: 0.12, rotor_inertia: 8.0e-6, viscous: 0.15, coulomb: 0.25,
         coulomb_velocity: 0.005, current_limit: 1.0, current_time_constant: 1.5e-4,
         encoder_counts: 131072, current_lsb: 0.001, current_noise: 0.003,
         rated_torque: 0.1, position_gain: 109.325, velocity_gain: 8.9225, velocity_integral_time: 0.009148}
