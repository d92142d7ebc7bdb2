# A Pareto front (issue 16): how much peak contact force each tenth of a millimetre of the rotor's excursion
# buys, for the touchdown bearing of the paper with a solid-lubricated sleeve.
#
# What it shows: the design question of studies/default_design.yaml with the excursion taken out of the
# constraints and made the second objective. tdb minimizes the worse peak radial contact force of the 3000 and
# 6000 r/min drops for excursion limits spaced evenly between the two ends of the front (the epsilon-constraint
# method, docs/MODEL.md §15), under the bearing's static safety, raceway pressure and heating limits, and proposes
# the knee as the compromise. `tdb run` writes pareto.csv (every solve, its design, both objectives and the local
# trade-off), pareto/point_K.yaml (a simulate study of each point on the front) and the report's front plot; the
# knee is the run's optimum (best.yaml, the verdicts, the drops of the report).
#
# Where the numbers come from: the model sections, bounds and constraints are those of studies/default_design.yaml
# (see its comments), except
#   contact.friction 0.05 fixed, not a design variable: a solid-lubricated (MoS2/PTFE-coated) sleeve. With the
#     friction free, the rotor can carry itself laterally on the end face's friction (above ~0.2: the journal and
#     the inner ring move together on the soft support and never touch radially), a regime the peak radial force
#     alone does not judge (its cost is the end face's rub; give materials.max_end_face_power_density to judge it)
#   points 10: the two anchors and 8 solves between them
# Result (measured 2026-12-22, `tdb run studies/pareto_force_excursion.yaml`, the idle 2-core machine):
#   10 points on the front in 15 s (309 designs, 2 drops each): from 3.5 kN at 0.454 mm (support 1e7 N/m,
#   the softest in the box) to 32 kN at 0.380 mm (1.5e8 N/m); the clearance stays at its 0.15 mm bound and the
#   damping at 5e4 N*s/m all along: only the support stiffness trades force for excursion, at about -170 kN per mm
#   near the soft end and -950 kN per mm near the stiff end. Knee: 17 kN at 0.396 mm (7.2e7 N/m).

study:
  name: pareto_force_excursion
  kind: optimize
  description: "Pareto front: the worse peak radial contact force of the 3000 and 6000 r/min drops against the rotor's excursion"

rotor:
  mass: 3000 kg                    # Table 1
  polar_inertia: 130 kg*m^2        # Table 1
  eccentricity: 0.02 mm            # Table 1 (balance quality G6.3)
  drop_speed: 3000 rpm             # §3, case 1 (each scenario below sets its own)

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
    axial_stiffness: 1e9 N/m
    axial_damping: 3e5 N*s/m       # the axial bounce dies out after several impacts, as in the paper
  drag:
    model: palmgren                # docs/MODEL.md §4
    friction: 0.0018               # Table 1, bearing internal COF (used by constant_friction)
    f0: 2                          # docs/MODEL.md §9: grease, single row
    viscosity: 20 mm^2/s           # docs/MODEL.md §9: grease-like

contact:
  law: hunt_crossley               # the paper's contact law
  friction: 0.05                   # a solid-lubricated sleeve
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

optimize:
  scenarios:                       # the paper's two drop cases (§3)
    - {name: drop_3000rpm, set: {rotor.drop_speed: 3000 rpm}}
    - {name: drop_6000rpm, set: {rotor.drop_speed: 6000 rpm}}
  design_variables:                # initial: the paper's design
    - {key: tdb.radial_clearance, lower: 0.15 mm, upper: 0.5 mm, initial: 0.3 mm, scale: linear}
    - {key: tdb.support.radial_stiffness, lower: 1e7 N/m, upper: 8e9 N/m, initial: 8.335e8 N/m, scale: log}
    - {key: tdb.support.radial_damping, lower: 1e3 N*s/m, upper: 5e4 N*s/m, initial: 5e3 N*s/m, scale: log}
  objective: {terms: [{metric: peak_radial_force_N, weight: 1}], aggregate: max}
  constraints:
    - {metric: min_static_safety, min: 1}                 # ISO 76, normal demands
    - {metric: peak_raceway_pressure_Pa, max: 4200 MPa}   # ISO 76 ball bearings
    - {metric: temperature_rise_K.inner_ring, max: 60}    # [K] the paper design's ~48 K plus a margin
    - {metric: max_temperature_K.balls, max: 120 degC}    # the grease's limit
  pareto: {metric: peak_excursion_m, aggregate: max, points: 10}   # the second objective: the excursion (worst drop)
  optimizer: {algorithm: LN_COBYLA, max_evaluations: 150, max_time: 90 s, initial_step: 0.3, xtol_rel: 1e-3, ftol_rel: 1e-4}
