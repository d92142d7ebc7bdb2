# The default design optimization (issue 6): the touchdown bearing of the paper, tuned for the drops it must
# survive.
#
# What it shows: starting from the paper's design (the model sections below, as paper_3000rpm.yaml), tdb tunes
# the radial clearance, the radial stiffness and damping of the outer-ring support and the rotor/ring friction
# coefficient to minimize the larger of the peak radial contact forces of two 1 s drops, at 3000 r/min (below
# the limit speed of about 4000 r/min: synchronous whirl) and at 6000 r/min (above it: dry-friction whip), while
# the inner ring may not heat up by more than 60 K in either drop (the paper design's 6000 r/min drop gives about
# 48 K). `tdb run` writes evaluations.csv (every design tried), summary.json (baseline vs optimum, constraint
# activity), best.yaml (a simulate study of the optimum: `tdb run best.yaml` repeats it) and prints what
# improved. A rerun with the same -o replays evaluations.csv instead of simulating again.
#
# Where the numbers come from:
#   the base design (every model section): the paper's Tables 1-2 and MODEL.md §9, as paper_3000rpm.yaml
#   scenarios: the paper's two drop cases (§3, cases 1 and 2), 1 s each (its Figure 6)
#   design bounds: clearance 0.15-0.5 mm around the paper's 0.3 mm (Table 1); support stiffness a decade each
#     side of MODEL.md §9's 8.335e8 N/m, damping 1e3-5e4 N*s/m around its 5e3; friction 0.05-0.3 around the
#     paper's 0.15 (dry steel on steel to a solid-lubricated contact)
#   temperature limit 60 K: a margin over the paper design's ~48 K that keeps the grease below ~80 degC
#   optimizer: LN_COBYLA (derivative-free, handles the temperature constraint natively), xtol_rel 1e-3: measured
#     on the 2-core machine it converges (NLOPT_XTOL_REACHED) after 62 designs in 8-15 s wall (each design = two
#     1 s drops run in parallel, ~0.12-0.25 s); budget 100 designs / 55 s as a safety net
# Result (measured): the optimum sits at the box corner of small clearance, soft and well-damped support, low
#   friction; peak radial force 485 kN -> 22 kN at 6000 r/min (the worse drop), objective -95 %; the inner-ring
#   temperature limit stays inactive (48 K -> 8 K).

study:
  name: default_design
  kind: optimize
  description: "Minimize the worse peak radial contact force of the 3000 and 6000 r/min drops (inner-ring heating <= 60 K)"

rotor:
  mass: 3000 kg                    # Table 1
  polar_inertia: 130 kg*m^2        # Table 1
  eccentricity: 0.02 mm            # Table 1 (balance quality G6.3)
  drop_speed: 3000 rpm             # §3, case 1 (each scenario below sets its own)

tdb:
  bore_diameter: 190 mm            # Table 1, inner ring
  outer_diameter: 260 mm           # Table 1, outer ring
  width: 33 mm                     # Table 1
  pitch_diameter: 225 mm           # MODEL.md §9: 71938 pitch diameter d_m
  end_face_outer_diameter: 210 mm  # MODEL.md §9: end-face annulus R_1..R_2 = 95..105 mm
  radial_clearance: 0.3 mm         # Table 1, h_b,r
  axial_clearance: 0.3 mm          # Table 1, h_b,a
  inner_ring_mass: 1.19 kg         # Table 1
  outer_ring_mass: 1.52 kg         # Table 1
  balls:                           # MODEL.md §9: linearized ball set; complement: MODEL.md §4 estimates
    radial_stiffness: 2e9 N/m
    radial_damping: 1e3 N*s/m
    axial_stiffness: 1e9 N/m
    axial_damping: 1e3 N*s/m
    count: 45
    diameter: 12 mm
    contact_angle: 25 deg
  support:                         # MODEL.md §9: outer ring to housing
    radial_stiffness: 8.335e8 N/m  # series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at 4000 r/min
    radial_damping: 5e3 N*s/m
    axial_stiffness: 1e9 N/m
    axial_damping: 3e5 N*s/m       # the axial bounce dies out after several impacts, as in the paper
  drag:
    model: palmgren                # MODEL.md §4
    friction: 0.0018               # Table 1, bearing internal COF (used by constant_friction)
    f0: 2                          # MODEL.md §9: grease, single row
    viscosity: 20 mm^2/s           # MODEL.md §9: grease-like

contact:
  law: hunt_crossley               # the paper's contact law
  friction: 0.15                   # Table 1, COF between rotor and inner ring
  kappa: 0.1 s/m                   # MODEL.md §9: middle of the paper's 0.08-0.2
  slip_velocity: contact_point     # MODEL.md §3 (paper_literal reproduces the paper's printed formula)
  radial:                          # MODEL.md §9: conformal line contact, nearly linear
    stiffness: 5e9 N/m
    exponent: 1.0
  axial:                           # MODEL.md §9: ~5 um static approach under m_r g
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
  ring:                            # GCr15 (SAE 52100): Table 2; density, expansion: MODEL.md §5
    elastic_modulus: 219 GPa
    poisson_ratio: 0.3
    thermal_conductivity: 40 W/(m*K)
    specific_heat: 450 J/(kg*K)
    density: 7830 kg/m^3
    thermal_expansion: 11.5e-6 1/K
  ball:                            # Si3N4: Table 2; density, expansion: MODEL.md §5
    elastic_modulus: 310 GPa
    poisson_ratio: 0.269
    thermal_conductivity: 3.5 W/(m*K)
    specific_heat: 800 J/(kg*K)
    density: 3200 kg/m^3
    thermal_expansion: 3.2e-6 1/K

thermal:                           # MODEL.md §5: the paper's lumped heat network (§2.3, Figure 4)
  enabled: true                    # the paper's Figure 6(f): temperatures of the parts
  ambient_temperature: 20 degC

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
    - {key: tdb.support.radial_stiffness, lower: 1e8 N/m, upper: 8e9 N/m, initial: 8.335e8 N/m, scale: log}
    - {key: tdb.support.radial_damping, lower: 1e3 N*s/m, upper: 5e4 N*s/m, initial: 5e3 N*s/m, scale: log}
    - {key: contact.friction, lower: 0.05, upper: 0.3, initial: 0.15, scale: linear}
  objective: {terms: [{metric: peak_radial_force_N, weight: 1}], aggregate: max}
  constraints: [{metric: temperature_rise_K.inner_ring, max: 60}]
  optimizer: {algorithm: LN_COBYLA, max_evaluations: 100, max_time: 55 s, xtol_rel: 1e-3, ftol_rel: 1e-4}
