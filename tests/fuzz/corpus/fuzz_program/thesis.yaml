# The thesis test trajectory (the project's default program): from home, three horizontal
# circles of radius 0.05, 0.10 and 0.15 m at z = 0.3 m about (0.55, 0), tool pointing down,
# each followed by a return home; 2 s per move with the thesis' pulse-acceleration profile,
# orientation by slerp, 1 s waits after the first two returns (irb140-sim --no-waits drops
# them: the thesis' generator ran the moves back to back, 18 s). Total 20 s.
# Home is q = 0: TCP (0.515, 0, 0.712), quaternion (sqrt(2)/2, 0, sqrt(2)/2, 0).
# Format: docs/trajectory-program.md
format: irb140-program/1
name: thesis test trajectory
angle_unit: deg
start: home
targets:
  home:   {joints: [0, 0, 0, 0, 0, 0]}
  small:  {position: [0.60, 0, 0.3], quaternion: [0, 0, 1, 0]}
  medium: {position: [0.65, 0, 0.3], quaternion: [0, 0, 1, 0]}
  large:  {position: [0.70, 0, 0.3], quaternion: [0, 0, 1, 0]}
defaults: {duration: 2, profile: pulse, zone: fine}
moves:
  - {type: MoveL, to: small, name: to circle 1}                                   # 1
  - {type: Circle, centre: [0.55, 0, 0.3], angle: 360, name: circle 1}            # 2
  - {type: MoveL, to: home, name: home 1}                                         # 3
  - {type: WaitTime, time: 1, name: wait 1}                                       # 4
  - {type: MoveL, to: medium, name: to circle 2}                                  # 5
  - {type: Circle, centre: [0.55, 0, 0.3], angle: 360, name: circle 2}            # 6
  - {type: MoveL, to: home, name: home 2}                                         # 7
  - {type: WaitTime, time: 1, name: wait 2}                                       # 8
  - {type: MoveL, to: large, name: to circle 3}                                   # 9
  - {type: Circle, centre: [0.55, 0, 0.3], angle: 360, name: circle 3}            # 10
  - {type: MoveL, to: home, name: home 3}                                         # 11
