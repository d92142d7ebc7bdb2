# Calibration of the paper's rotor: fit the contact and support parameters to three recorded drops.
#
# What it shows: kappa (Hunt-Crossley damping), the axial stiffness and the axial damping of the bearing's
# support are fitted jointly to three drops recorded at axial clearances 0.2, 0.3 and 0.4 mm (rotor axial
# position z and the axial force on the bearing over the first 60 ms: the axial bounces). The fit starts a
# factor 3 away from the truth. The output gives each estimate with its standard error, the correlations, an
# identifiability verdict and what the data constrain: kappa only through kappa * v_impact, which is why drops
# at different clearances (different impact speeds) are fitted together.
#
# Where the data come from: studies/data/drop_ca*.csv are SYNTHETIC, made with tdb's own simulator at the
# "true" values contact.kappa = 0.1 s/m, tdb.support.axial_stiffness = 1e9 N/m, tdb.support.axial_damping =
# 3e5 N*s/m, with Gaussian sensor noise (z: 1 um, axial force: 200 N) and a small sensor bias (2 um, 150 N),
# which the fit estimates as offsets. Each file's header comment says so and gives the command that remakes it:
#   build/bin/tdb_make_calibration_data studies/paper_3000rpm.yaml studies/data
# The model sections are the paper's (studies/paper_3000rpm.yaml) with the fitted keys at their starting values.
# Run: tdb run studies/paper_calibration.yaml  (writes summary.json, traces.csv and calibrated.yaml)

study:
  name: paper_calibration
  kind: calibrate
  description: "Fit kappa and the axial support stiffness and damping to three synthetic drops of the paper's rotor"

rotor:
  mass: 3000 kg                    # Table 1
  polar_inertia: 130 kg*m^2        # Table 1
  eccentricity: 0.02 mm            # Table 1 (balance quality G6.3)
  drop_speed: 3000 rpm             # §3, case 1

tdb:
  bore_diameter: 190 mm            # Table 1, inner ring
  outer_diameter: 260 mm           # Table 1, outer ring
  width: 33 mm                     # Table 1
  pitch_diameter: 225 mm           # docs/MODEL.md §9: 71938 pitch diameter d_m
  end_face_outer_diameter: 210 mm  # docs/MODEL.md §9: end-face annulus R_1..R_2 = 95..105 mm
  radial_clearance: 0.3 mm         # Table 1, h_b,r
  axial_clearance: 0.3 mm          # Table 1, h_b,a
  inner_ring_mass: 1.19 kg         # Table 1
  outer_ring_mass: 1.52 kg         # Table 1
  balls:                           # docs/MODEL.md §9: linearized ball set; complement: docs/MODEL.md §4 estimates
    radial_stiffness: 2e9 N/m
    radial_damping: 1e3 N*s/m
    axial_stiffness: 1e9 N/m
    axial_damping: 1e3 N*s/m
    count: 45
    diameter: 12 mm
    contact_angle: 25 deg
  support:                         # docs/MODEL.md §9: outer ring to housing
    radial_stiffness: 8.335e8 N/m  # series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at 4000 r/min
    radial_damping: 5e3 N*s/m
    axial_stiffness: 3e9 N/m       # starting value of the fit (truth 1e9 N/m)
    axial_damping: 1e5 N*s/m       # starting value of the fit (truth 3e5 N*s/m)
  drag:
    model: palmgren                # docs/MODEL.md §4
    friction: 0.0018               # Table 1, bearing internal COF (used by constant_friction)
    f0: 2                          # docs/MODEL.md §9: grease, single row
    viscosity: 20 mm^2/s           # docs/MODEL.md §9: grease-like

contact:
  law: hunt_crossley               # the paper's contact law
  friction: 0.15                   # Table 1, COF between rotor and inner ring
  kappa: 0.3 s/m                   # starting value of the fit (truth 0.1 s/m)
  slip_velocity: contact_point     # docs/MODEL.md §3 (paper_literal reproduces the paper's printed formula)
  radial:                          # docs/MODEL.md §9: conformal line contact, nearly linear
    stiffness: 5e9 N/m
    exponent: 1.0
  axial:                           # docs/MODEL.md §9: ~5 um static approach under m_r g
    stiffness: 2.5e12 N/m^1.5
    exponent: 1.5

materials:
  rotor:                           # carbon steel: Table 2; density, expansion: handbook
    elastic_modulus: 210 GPa
    poisson_ratio: 0.31
    thermal_conductivity: 50 W/(m*K)
    specific_heat: 480 J/(kg*K)
    density: 7850 kg/m^3
    thermal_expansion: 11.7e-6 1/K
  ring:                            # GCr15 (SAE 52100): Table 2; density, expansion: docs/MODEL.md §5
    elastic_modulus: 219 GPa
    poisson_ratio: 0.3
    thermal_conductivity: 40 W/(m*K)
    specific_heat: 450 J/(kg*K)
    density: 7830 kg/m^3
    thermal_expansion: 11.5e-6 1/K
  ball:                            # Si3N4: Table 2; density, expansion: docs/MODEL.md §5
    elastic_modulus: 310 GPa
    poisson_ratio: 0.269
    thermal_conductivity: 3.5 W/(m*K)
    specific_heat: 800 J/(kg*K)
    density: 3200 kg/m^3
    thermal_expansion: 3.2e-6 1/K

thermal:                           # docs/MODEL.md §5: the paper's lumped heat network (§2.3, Figure 4)
  enabled: true                    # the paper's Figure 5(f): temperatures of the parts
  ambient_temperature: 20 degC

environment:
  gravity: 9.81 m/s^2

simulation:
  duration: 60 ms                  # each drop is simulated over its recording (60 ms: the first axial bounces)
  output_interval: 0.1 ms

calibrate:
  drops:
    - file: data/drop_ca0.2mm.csv            # relative to this file
      set: {tdb.axial_clearance: 0.2 mm}     # the clearance the drop was recorded at
      columns: &columns
        t: {column: time, unit: ms}
        z: {column: z_um, unit: um, offset: 0 um}
        axial_force: {column: Fa_kN, unit: kN, offset: 0 kN}
    - file: data/drop_ca0.3mm.csv
      set: {tdb.axial_clearance: 0.3 mm}
      columns: *columns
    - file: data/drop_ca0.4mm.csv
      set: {tdb.axial_clearance: 0.4 mm}
      columns: *columns
  parameters:
    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.3 s/m}
    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 3e9 N/m, scale: log}
    - {key: tdb.support.axial_damping, lower: 1e4 N*s/m, upper: 3e6 N*s/m, initial: 1e5 N*s/m, scale: log}
  time_series:                               # sigma: the sensor noise; offsets fitted for the sensor bias
    - {channel: z, sigma: 1 um, until: 60 ms, estimate_offset: true}
    - {channel: axial_force, sigma: 200 N, until: 60 ms, estimate_offset: true}
  loss: {kind: none}                         # Gaussian noise: plain least squares
  max_iterations: 30
  relative_tolerance: 1e-6                   # integrator tolerance of every fitted simulation
