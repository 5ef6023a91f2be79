# Payload identification excitation (docs/identification.md, "Payload"), in the spirit of
# ABB's LoadIdentify: 5 s near one pose (the zero pose, where the wrist axes 4 and 6 are
# horizontal and 5 is horizontal too), the wrist joints 4..6 swinging 37..78 deg, joints 2 and 3
# 7..12 deg, joint 1 at rest. Finite Fourier series of 3 harmonics of 0.4 Hz, 2 periods, from
# rest and back (sum_k a_k = 0, sum_k k*b_k = 0 per joint). Joint ranges over a period [deg]:
# q2 -7.4..7.4, q3 0..12.2, q4 -36.5..36.5, q5 0..63.8, q6 -13.7..63.7; peak |qd| 0.5, 0.4,
# 1.85, 1.82, 3.76 rad/s; peak |qdd| 1.7, 1.2, 12, 7.0, 22 rad/s^2 (joints 2..6).
format: irb140-program/1
name: payload-excitation
angle_unit: rad
start: {joints: [0, 0, 0, 0, 0, 0]}
moves:
  - type: Fourier
    name: payload-excitation
    frequency: 0.4
    periods: 2
    a:
      - [0, 0, 0]
      - [0.25, -0.25, 0]
      - [0, 0, 0]
      - [1.2, 0, -1.2]
      - [0, 0, 0]
      - [0, 1.6, -1.6]
    b:
      - [0, 0, 0]
      - [0, 0, 0]
      - [0.3, 0, -0.1]
      - [0, 0, 0]
      - [1.4, -0.7, 0]
      - [0.9, -0.45, 0]
