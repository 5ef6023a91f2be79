# 2-link planar arm of Kelly & Santibanez, "Control de Movimiento de Robots Manipuladores",
# example 11.2: a check of the dynamics against its closed-form M, C, G.
# Units: m, kg, kg*m^2, N*m; angles in deg.
# Both joint axes (z) are horizontal and x0 points down, so q is measured from the downward
# vertical as in the book, and gravity acts along +x0.
# COM of link i in {S_i}, which sits at the link's distal end: (lc_i - l_i, 0, 0) with
# l = 0.45, lc1 = 0.091, lc2 = 0.048. Izz = I_i about the COM; Ixx = Iyy = I_i only make
# the tensor physical (they do not act in the plane). Limits are generous placeholders.
# Format: docs/model-file.md
format: irb140-model/1
name: Kelly-Santibanez 2-link arm
angle_unit: deg
gravity: [9.80665, 0, 0]       # m/s^2 in {S_0}, x0 down
links:
  - dh: {theta_offset: 0, d: 0, a: 0.45, alpha: 0}
    mass: 23.902
    com: [-0.359, 0, 0]
    inertia: {xx: 1.266, yy: 1.266, zz: 1.266, yz: 0, xz: 0, xy: 0}
    limits: {q_min: -360, q_max: 360, qd_max: 3600, qdd_max: 36000, tau_max: 1000, slew_max: 1e6}
  - dh: {theta_offset: 0, d: 0, a: 0.45, alpha: 0}
    mass: 3.880
    com: [-0.402, 0, 0]
    inertia: {xx: 0.093, yy: 0.093, zz: 0.093, yz: 0, xz: 0, xy: 0}
    limits: {q_min: -360, q_max: 360, qd_max: 3600, qdd_max: 36000, tau_max: 1000, slew_max: 1e6}
