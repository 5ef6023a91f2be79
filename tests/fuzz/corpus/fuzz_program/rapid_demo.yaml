# A RAPID-style example: MoveJ to a start, MoveL at v300, two MoveC half circles (as in the
# thesis' RobotStudio version), a jerk-limited MoveL back, all with zone fine.
# Format: docs/trajectory-program.md
format: irb140-program/1
name: RAPID-style demo
angle_unit: deg
start: home
targets:
  home:  {joints: [0, 0, 0, 0, 0, 0]}
  above: {joints: [0, 20, -10, 0, 80, 0]}
  p1:    {position: [0.60, 0, 0.3], quaternion: [0, 0, 1, 0]}
  p2:    {position: [0.50, 0, 0.3], quaternion: [0, 0, 1, 0]}
defaults: {speed: v300, profile: trapezoid, zone: fine}
moves:
  - {type: MoveJ, to: above, joint_speed: 0.5, name: approach}
  - {type: MoveL, to: p1, name: to circle}
  - {type: MoveC, via: {position: [0.55, 0.05, 0.3], quaternion: [0, 0, 1, 0]}, to: p2, name: half 1}
  - {type: MoveC, via: [0.55, -0.05, 0.3], to: p1, name: half 2}
  - {type: WaitTime, time: 0.5}
  - {type: MoveL, to: home, profile: jerk, speed: v200, name: home}
