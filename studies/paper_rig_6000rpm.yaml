# The paper's test rig (its §2, Figure 1) at 6000 r/min: both touchdown bearings, the rotor free to tilt.
#
# What it shows: the rotor of studies/paper_6000rpm.yaml, now a rigid body with the lateral position and the two
# tilt angles of its axis, dropping on the upper TDB (axial and radial load, as the paper's single-plane model)
# and the lower TDB (radial load only). The static unbalance sits at the mass centre midway between the planes,
# so both bearings take the whirl; the upper one also the axial bounce and the end-face friction that spins its
# ring up, the lower one's ring spins up through the radial rub alone. Above the single-plane model's limit
# speed (about 4000 r/min), where that model whips.
#
# Where the numbers come from: every key of studies/paper_6000rpm.yaml (the paper's Tables 1 and 2, docs/MODEL.md
# §9), both bearings the same pair of 71938AC (paper §2.1). The rotor's transverse inertia and the heights of the
# TDB planes are not in the paper: estimates (docs/MODEL.md §17), to be replaced by the machine's.
# Run: tdb run studies/paper_rig_6000rpm.yaml  (writes summary.json with "bearings": upper and lower,
# timeseries.csv of the upper TDB's plane, timeseries_lower.csv, rotor.csv)

study:
  name: paper_rig_6000rpm
  kind: simulate
  description: "The paper's test rig at 6000 r/min: a rigid rotor with tilt dropping on its upper and lower TDB"

rotor:
  configuration: rigid_rotor       # both TDBs, the rotor tilting (docs/MODEL.md §17)
  transverse_inertia: 700 kg*m^2   # estimate: a solid cylinder of the rotor's mass and polar inertia, 1.6 m long
  upper_tdb_height: 0.7 m          # estimate: the TDB planes 1.4 m apart, the mass centre midway
  lower_tdb_height: -0.7 m         # estimate
  mass: 3000 kg                    # Table 1
  polar_inertia: 130 kg*m^2        # Table 1
  eccentricity: 0.02 mm            # Table 1 (balance quality G6.3)
  drop_speed: 6000 rpm             # §3, case 2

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
  bearing_count: 2                 # §2.1: a pair of 71938AC
  arrangement: face_to_face        # §2.1: installed face to face
  balls:                           # docs/MODEL.md §9: linearized ball set; complement: docs/MODEL.md §4 estimates
    radial_stiffness: 2e9 N/m
    radial_damping: 1e3 N*s/m
    axial_stiffness: 1e9 N/m
    axial_damping: 1e3 N*s/m
    count: 45
    diameter: 12 mm
    contact_angle: 25 deg
    inner_groove_curvature: 0.52   # docs/MODEL.md §12: ISO 76/281's limit, catalogue-typical (not in the paper)
    outer_groove_curvature: 0.53
  support:                         # docs/MODEL.md §9: outer ring to housing
    radial_stiffness: 8.335e8 N/m  # series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at 4000 r/min
    radial_damping: 5e3 N*s/m
    axial_stiffness: 1e9 N/m
    axial_damping: 3e5 N*s/m       # the axial bounce dies out after several impacts, as in the paper
  drag:
    model: palmgren                # docs/MODEL.md §4
    friction: 0.0018               # Table 1, bearing internal COF (used by constant_friction)
    f0: 2                          # docs/MODEL.md §9: grease, single row
    viscosity: 20 mm^2/s           # docs/MODEL.md §9: grease-like
  lower:                           # the lower TDB: the same pair of 71938AC (paper §2.1), radial load only
    bore_diameter: 190 mm            # Table 1, inner ring
    outer_diameter: 260 mm           # Table 1, outer ring
    width: 33 mm                     # Table 1
    pitch_diameter: 225 mm           # docs/MODEL.md §9: 71938 pitch diameter d_m
    end_face_outer_diameter: 210 mm  # docs/MODEL.md §9: end-face annulus R_1..R_2 = 95..105 mm
    radial_clearance: 0.3 mm         # Table 1, h_b,r
    inner_ring_mass: 1.19 kg         # Table 1
    outer_ring_mass: 1.52 kg         # Table 1
    bearing_count: 2                 # §2.1: a pair of 71938AC
    arrangement: face_to_face        # §2.1: installed face to face
    balls:                           # docs/MODEL.md §9: linearized ball set; complement: docs/MODEL.md §4 estimates
      radial_stiffness: 2e9 N/m
      radial_damping: 1e3 N*s/m
      axial_stiffness: 1e9 N/m
      axial_damping: 1e3 N*s/m
      count: 45
      diameter: 12 mm
      contact_angle: 25 deg
      inner_groove_curvature: 0.52   # docs/MODEL.md §12: ISO 76/281's limit, catalogue-typical (not in the paper)
      outer_groove_curvature: 0.53
    support:                         # docs/MODEL.md §9: outer ring to housing
      radial_stiffness: 8.335e8 N/m  # series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at 4000 r/min
      radial_damping: 5e3 N*s/m
      axial_stiffness: 1e9 N/m
      axial_damping: 3e5 N*s/m       # the axial bounce dies out after several impacts, as in the paper
    drag:
      model: palmgren                # docs/MODEL.md §4
      friction: 0.0018               # Table 1, bearing internal COF (used by constant_friction)
      f0: 2                          # docs/MODEL.md §9: grease, single row
      viscosity: 20 mm^2/s           # docs/MODEL.md §9: grease-like

contact:
  law: hunt_crossley               # the paper's contact law
  friction: 0.15                   # Table 1, COF between rotor and inner ring
  kappa: 0.1 s/m                   # docs/MODEL.md §9: middle of the paper's 0.08-0.2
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
  enabled: true                    # the paper's Figure 6(f): temperatures of the parts
  ambient_temperature: 20 degC

gaps:                              # docs/MODEL.md §13: radial gaps around the rotor, from the housing axis
  # The paper does not give the magnetic bearings' air gap. Estimate: the touchdown clearance is usually about
  # half the air gap (a design rule of magnetic-bearing machines, e.g. Schweitzer and Maslen, Magnetic Bearings,
  # 2009, on touchdown bearings), so 2 x 0.3 mm. Seals and other stators are not described: not judged.
  magnetic_bearing_air_gap: 0.6 mm

environment:
  gravity: 9.81 m/s^2

simulation:
  duration: 1 s                    # the paper's Figure 6
  output_interval: 0.1 ms
