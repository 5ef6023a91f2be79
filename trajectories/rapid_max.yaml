# The RAPID-style demo's paths (rapid_demo.yaml: MoveJ, MoveL, two MoveC, MoveL) at the arm's
# limits: the MoveJ and the MoveCs at `speed: max`, the MoveLs at 80 % of their time-optimal
# profile (docs/trajectory-program.md, "Speed").
# Format: docs/trajectory-program.md
format: irb140-program/1
name: RAPID-style demo at speed max
angle_unit: deg
start: home
targets:
  home:  {joints: [0, 0, 0, 0, 0, 0]}
  above: {joints: [0, 20, -10, 0, 80, 0]}
  p1:    {position: [0.60, 0, 0.3], quaternion: [0, 0, 1, 0]}
  p2:    {position: [0.50, 0, 0.3], quaternion: [0, 0, 1, 0]}
defaults: {speed: max, zone: fine}
moves:
  - {type: MoveJ, to: above, name: approach}
  - {type: MoveL, to: p1, speed: 80 %, name: to circle}
  - {type: MoveC, via: {position: [0.55, 0.05, 0.3], quaternion: [0, 0, 1, 0]}, to: p2, name: half 1}
  - {type: MoveC, via: [0.55, -0.05, 0.3], to: p1, name: half 2}
  - {type: WaitTime, time: 0.5}
  - {type: MoveL, to: home, speed: 80 %, name: home}
