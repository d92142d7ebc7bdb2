# The default design optimization (issues 6 and 16): the touchdown bearing of the paper, tuned for the drops it
# must survive, under the limits a design review checks.
#
# What it shows: starting from the paper's design (the model sections below, as paper_3000rpm.yaml), tdb tunes
# the radial clearance, the radial stiffness and damping of the outer-ring support and the rotor/ring friction
# coefficient to minimize the larger of the peak radial contact forces of two 1 s drops, at 3000 r/min (below
# the limit speed of about 4000 r/min: synchronous whirl) and at 6000 r/min (above it: dry-friction whip),
# subject to the design criteria of a review: the rotor's excursion against the magnetic bearings' air gap, the
# bearing's static safety and raceway pressure (ISO 76), and the heating of the rings and balls. The paper's
# design fails three of them (excursion 1.2 mm, s0 0.36, raceway 6.4 GPa at 6000 r/min), so the optimizer first
# has to find a design that survives. `tdb run` writes evaluations.csv (every design tried), summary.json
# (baseline vs optimum, constraint activity, what holds the optimum), best.yaml (a simulate study of the optimum:
# `tdb run best.yaml` repeats it) and prints what improved. A rerun with the same -o replays evaluations.csv.
#
# Where the numbers come from:
#   the base design (every model section): the paper's Tables 1-2 and docs/MODEL.md §9, as paper_3000rpm.yaml
#   scenarios: the paper's two drop cases (§3, cases 1 and 2), 1 s each (its Figure 6)
#   design bounds, each a limit of the machine rather than a search window:
#     radial clearance >= 0.15 mm: the TDB clearance must stay above the rotor's excursion in levitated
#       operation (AMB control tolerance, runout, the journal's thermal growth); 0.15 mm is about 0.8 per mille
#       of the 190 mm journal, the tight end of practice (the paper has 0.3 mm, Table 1); <= 0.5 mm keeps the
#       TDB inside the usual half of an AMB air gap
#     support stiffness 1e7..8e9 N/m (log): from the softest elastomer (O-ring) mounts to a decade above
#       docs/MODEL.md §9's 8.335e8 N/m. A softer mount lowers the contact force but lets the rotor travel
#       further (clearance + support deflection): how soft it may be is the excursion constraint's to say
#     support damping 1e3..5e4 N*s/m (log): around docs/MODEL.md §9's 5e3; 5e4 N*s/m is about what an elastomer or
#       squeeze-film mount of this size gives
#     friction 0.05..0.3: 0.05 is a solid-lubricated (MoS2/PTFE-coated) sleeve, the lowest that lasts; 0.3 dry
#       steel on steel (the paper's 0.15, Table 1)
#   constraints (every scenario must meet each; the verdicts of the report judge the same criteria):
#     excursion <= 0.4 mm: two thirds of the magnetic bearings' 0.6 mm air gap (gaps: below), a third of it kept
#       as margin for what the single-plane model leaves out (the rotor's tilt between the two TDB planes, the
#       stator's own runout); an assumption to be replaced by the machine's drawing
#     static safety s0 >= 1: ISO 76's s0 = C0/P0 for normal demands on the bearing (SKF, Rolling bearings
#       catalogue, "static safety factor"; materials.min_static_safety's default)
#     raceway pressure <= 4200 MPa: ISO 76's limiting contact stress of a ball bearing (4200 MPa, the stress at
#       which C0 is defined; materials.allowable_raceway_pressure's default)
#     inner-ring heating <= 60 K within the drop: a margin over the paper design's ~48 K that keeps the grease
#       below ~80 degC; balls <= 120 degC: the grease's limit (thermal.lubricant_max_temperature's default)
#   optimizer: LN_COBYLA (derivative-free, handles the constraints natively), initial step 0.3 of each box width
#     (from the paper's infeasible design, smaller first steps let it settle on a stiff, violating local
#     minimum: 0.2 does, 0.25-0.5 all find the optimum below), xtol_rel 1e-3; budget 150 designs / 90 s as a
#     safety net (each design = two 1 s drops run in parallel, ~0.1-0.25 s)
# Result (measured, `tdb run studies/default_design.yaml`; `tdb bench --optimize` times it): converges after
#   about 60 designs on an optimum held by the excursion constraint: clearance 0.15 mm, support 6.4e7 N/m (inside
#   its box: softer would let the rotor reach further than 0.4 mm) and 5e4 N*s/m, friction 0.05. The soft support
#   puts the rotor-on-TDB natural frequency sqrt(K_eff/m_r) below both drops: both whip, gently, the whirl held
#   near that low natural frequency; peak radial force 483 kN -> 15 kN at 6000 r/min (the worse drop), objective
#   -97 %. The report says what holds it (the excursion limit, with its multiplier) and what relaxing each bound
#   or limit would buy.

study:
  name: default_design
  kind: optimize
  description: "Minimize the worse peak radial contact force of the 3000 and 6000 r/min drops under the review's limits (excursion, s0, raceway pressure, heating)"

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

optimize:
  scenarios:                       # the paper's two drop cases (§3)
    - {name: drop_3000rpm, set: {rotor.drop_speed: 3000 rpm}}
    - {name: drop_6000rpm, set: {rotor.drop_speed: 6000 rpm}}
  design_variables:                # initial: the paper's design
    - {key: tdb.radial_clearance, lower: 0.15 mm, upper: 0.5 mm, initial: 0.3 mm, scale: linear}
    - {key: tdb.support.radial_stiffness, lower: 1e7 N/m, upper: 8e9 N/m, initial: 8.335e8 N/m, scale: log}
    - {key: tdb.support.radial_damping, lower: 1e3 N*s/m, upper: 5e4 N*s/m, initial: 5e3 N*s/m, scale: log}
    - {key: contact.friction, lower: 0.05, upper: 0.3, initial: 0.15, scale: linear}
  objective: {terms: [{metric: peak_radial_force_N, weight: 1}], aggregate: max}
  constraints:
    - {metric: peak_excursion_m, max: 0.4 mm}             # 2/3 of the 0.6 mm air gap (assumption, see above)
    - {metric: min_static_safety, min: 1}                 # ISO 76, normal demands
    - {metric: peak_raceway_pressure_Pa, max: 4200 MPa}   # ISO 76 ball bearings
    - {metric: temperature_rise_K.inner_ring, max: 60}    # [K] the paper design's ~48 K plus a margin
    - {metric: max_temperature_K.balls, max: 120 degC}    # the grease's limit
  optimizer: {algorithm: LN_COBYLA, max_evaluations: 150, max_time: 90 s, initial_step: 0.3, xtol_rel: 1e-3, ftol_rel: 1e-4}
