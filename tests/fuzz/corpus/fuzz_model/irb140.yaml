# ABB IRB 140, the reference model (the same numbers as irb140_model_reference()).
# Units: m, kg, kg*m^2, N*m, N*m/s; angles, speeds and accelerations in deg, deg/s, deg/s^2.
# Sources: DH table, masses, COMs and inertias from the 2019 University of Almeria thesis
# "Kinematic and dynamic modeling of the Robot ABB IRB 140" (CAD at uniform density);
# ranges and speeds from the ABB product specification; wrist torques (joints 4-6) from ABB;
# joint 1-3 torques, all accelerations and slew rates are assumed.
# COM and inertia (about the COM) are in the link's own DH frame {S_i}.
# Format: docs/model-file.md
format: irb140-model/1
name: ABB IRB 140
angle_unit: deg
gravity: [0, 0, -9.80665]      # m/s^2 in the base frame {S_0}, z0 up
tool_length: 0.0               # m, L_h along z6 (bare flange)
links:
  - dh: {theta_offset: 0, d: 0.352, a: 0.070, alpha: -90}
    mass: 34.56013977
    com: [-0.0419443, 0.0886819, 0.0438186]
    inertia: {xx: 0.508524, yy: 0.456961, zz: 0.461318, yz: 0.068918, xz: -0.00146701, xy: 0.0523087}
    limits: {q_min: -180, q_max: 180, qd_max: 200, qdd_max: 2000, tau_max: 150, slew_max: 1e5}
  - dh: {theta_offset: 90, d: 0, a: -0.360, alpha: 0}
    mass: 15.99814611
    com: [0.161989, 0.00979472, -0.0921779]
    inertia: {xx: 0.0952241, yy: 0.327313, zz: 0.276049, yz: -0.00105662, xz: -0.0382749, xy: -0.00384372}
    limits: {q_min: -90, q_max: 110, qd_max: 200, qdd_max: 2000, tau_max: 150, slew_max: 1e5}
  - dh: {theta_offset: 0, d: 0, a: 0, alpha: 90}
    mass: 16.97933464
    com: [0.00570679, 0.007527, 0.0195804]
    inertia: {xx: 0.182447, yy: 0.199252, zz: 0.0685502, yz: 0.00640664, xz: -0.00402342, xy: -0.000769641}
    limits: {q_min: -230, q_max: 50, qd_max: 260, qdd_max: 2000, tau_max: 150, slew_max: 1e5}
  - dh: {theta_offset: 0, d: 0.380, a: 0, alpha: -90}
    mass: 3.739855737
    com: [0.00142883, 0.0682882, -0.00122517]
    inertia: {xx: 0.0172493, yy: 0.00733781, zz: 0.0153991, yz: -0.000436025, xz: -6.90193e-06, xy: -0.000124383}
    limits: {q_min: -200, q_max: 200, qd_max: 360, qdd_max: 4000, tau_max: 8.58, slew_max: 1e5}
  - dh: {theta_offset: 0, d: 0, a: 0, alpha: 90}
    mass: 0.303969
    com: [0.000164849, 0.000619119, -0.00140587]
    inertia: {xx: 0.000145763, yy: 0.000238175, zz: 0.000151397, yz: -2.64639e-07, xz: -8.71253e-07, xy: 2.05448e-08}
    limits: {q_min: -115, q_max: 115, qd_max: 360, qdd_max: 4000, tau_max: 8.58, slew_max: 1e5}
  - dh: {theta_offset: 0, d: 0.065, a: 0, alpha: 0}
    mass: 0.054966342
    com: [0.000224358, -3.08768e-07, -0.0129399]
    inertia: {xx: 1.33687e-05, yy: 1.31196e-05, zz: 1.27092e-05, yz: 1.31964e-10, xz: -9.71246e-08, xy: 3.18105e-10}
    limits: {q_min: -400, q_max: 400, qd_max: 450, qdd_max: 4000, tau_max: 4.91, slew_max: 1e5}
