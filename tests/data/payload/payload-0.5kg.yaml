# A 0.5 kg payload 150 mm out from the flange, off its axis (a test truth: docs/identification.md).
format: irb140-payload/1
mass: 0.5
com: [0.02, -0.03, 0.15]
inertia: {xx: 6.0e-4, yy: 5.0e-4, zz: 3.0e-4, yz: 0, xz: 2.0e-5, xy: -1.0e-5}
