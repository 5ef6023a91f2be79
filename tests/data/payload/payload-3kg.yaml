# A 3 kg payload 100 mm out from the flange, 45 mm off its axis (a test truth: docs/identification.md).
format: irb140-payload/1
mass: 3.0
com: [0.04, 0.02, 0.10]
inertia: {xx: 0.012, yy: 0.010, zz: 0.008, yz: 0.0005, xz: 0, xy: 0.001}
