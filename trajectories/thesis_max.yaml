# The thesis test trajectory (thesis.yaml) at the arm's limits: the same moves, each at
# `speed: max`, the time-optimal profile under the model's joint velocity, acceleration and
# torque limits (docs/trajectory-program.md, "Speed"); the 1 s waits stay.
# Format: docs/trajectory-program.md
format: irb140-program/1
name: thesis test trajectory at speed max
angle_unit: deg
start: home
targets:
  home:   {joints: [0, 0, 0, 0, 0, 0]}
  small:  {position: [0.60, 0, 0.3], quaternion: [0, 0, 1, 0]}
  medium: {position: [0.65, 0, 0.3], quaternion: [0, 0, 1, 0]}
  large:  {position: [0.70, 0, 0.3], quaternion: [0, 0, 1, 0]}
defaults: {speed: max, zone: fine}
moves:
  - {type: MoveL, to: small, name: to circle 1}
  - {type: Circle, centre: [0.55, 0, 0.3], angle: 360, name: circle 1}
  - {type: MoveL, to: home, name: home 1}
  - {type: WaitTime, time: 1, name: wait 1}
  - {type: MoveL, to: medium, name: to circle 2}
  - {type: Circle, centre: [0.55, 0, 0.3], angle: 360, name: circle 2}
  - {type: MoveL, to: home, name: home 2}
  - {type: WaitTime, time: 1, name: wait 2}
  - {type: MoveL, to: large, name: to circle 3}
  - {type: Circle, centre: [0.55, 0, 0.3], angle: 360, name: circle 3}
  - {type: MoveL, to: home, name: home 3}
