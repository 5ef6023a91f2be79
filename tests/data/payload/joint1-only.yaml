# Only joint 1 moves (5 s): the payload's parameters are not all determined by these data
# (the bad-excitation test of irb140-ident payload, tools/ident/CMakeLists.txt).
format: irb140-program/1
name: joint1-only
angle_unit: rad
start: {joints: [0, 0, 0, 0, 0, 0]}
moves:
  - type: Fourier
    name: joint1-only
    frequency: 0.4
    periods: 2
    a:
      - [0.5, -0.5, 0]
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
    b:
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
      - [0, 0, 0]
