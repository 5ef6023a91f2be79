# A 6 kg payload (the IRB 140's rated load) 60 mm out from the flange, 30 mm off its axis
# (a test truth: docs/identification.md).
format: irb140-payload/1
mass: 6.0
com: [0.0, 0.03, 0.06]
inertia: {xx: 0.030, yy: 0.028, zz: 0.020, yz: -0.001, xz: 0.0005, xy: 0}
