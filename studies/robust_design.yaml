# Robust design (issue 16, item 3): the support of the paper's touchdown bearing chosen for the worst case over
# the rotor/ring friction coefficient 0.1-0.3, against the design chosen for the paper's 0.15 alone.
#
# What it shows: tdb minimizes the rotor's largest excursion from the housing axis (toward the magnetic bearings'
# 0.6 mm air gap and the seals) over the paper's two drops by the radial clearance and the outer-ring support's
# radial stiffness and damping, without overloading the bearing's balls (raceway pressure, static safety). A soft
# support takes the impact gently (low ball loads) but deflects; a stiff one deflects little but loads the balls and
# whips harder; in between the excursion has a minimum. The friction coefficient is not known to better than
# 0.1-0.3 (dry steel on steel, worn or polished, a trace of grease): a higher friction drives the whip harder, which
# raises both the excursion and the ball loads. The robust design judges every design on 6 friction samples (a
# Latin hypercube over the range, seed 1) and takes the worst sample for the objective and for each constraint;
# the same run also finds the nominal optimum (friction 0.15 only) and judges it on the same samples.
# Result (measured, `tdb run studies/robust_design.yaml`; README "Robust design"):
#   nominal optimum: clearance 0.15 mm, support 2.31e8 N/m and 5e4 N*s/m, where the excursion is least at friction
#     0.15 (0.52 mm); over the samples its raceway pressure reaches 4270 MPa (friction 0.28): above the limit
#   robust optimum: clearance 0.15 mm, support 1.79e8 N/m and 5e4 N*s/m: softer, held by the raceway-pressure
#     limit at the worst sample (4192 MPa, active); it costs excursion, 0.565 against 0.521 mm at the nominal
#     friction and 0.675 against 0.647 mm at the worst sample
#   both exceed the 0.6 mm air gap at the samples of friction 0.26 and 0.28 (the robust one from 0.22): in this box
#     no design keeps the rotor off the magnetic bearings at friction 0.3, which the nominal optimization alone
#     does not show
# The report's "Robust design" section shows both designs over the samples, with the metrics against friction.
#
# Design variables, and why not the friction: the friction is what is uncertain, so it cannot be designed (the
# default study's friction variable assumes a coating whose coefficient is known); what the designer does choose
# is the clearance and the support's stiffness and damping.
#   radial clearance 0.15-0.5 mm, support stiffness 1e7-8e9 N/m (log), support damping 1e3-5e4 N*s/m (log): the
#   default study's bounds, each a limit of the machine (studies/default_design.yaml gives their sources)
# Objective: the larger of the two drops' peak excursion (peak_excursion_m), worst over the samples; reference: the
#   baseline's (the paper's design), so that J = 1 is the paper design's worst case.
# Constraints (the design criteria of the bearing; worst over the samples, the worse drop):
#   peak_raceway_pressure_Pa <= 4200 MPa: materials.allowable_raceway_pressure (ISO 76 bases the static load rating
#     C0 of ball bearings on 4200 MPa)
#   min_static_safety >= 1: materials.min_static_safety (ISO 76 and catalogues: s0 = C0 / P0 >= 1 for normal
#     demands; 1.5-2 are asked against shock, so this is the least the bearing must do)
#   feasibility_tolerance 1e-3 (4 MPa of the pressure limit): below what the model resolves
# Uncertainty: contact.friction uniform 0.1-0.3 (issue 16: a lightly greased or polished contact to dry steel on
#   steel, the 0.3 of studies/default_design.yaml; the paper's 0.15, Table 1, is the nominal value above), 6
#   Latin-hypercube samples, seed 1, aggregate worst for the objective and the constraints.
# Drops: the paper's two cases (§3) at 3000 and 6000 r/min, 1 s each (its Figure 6, as the default study): the
#   whip's orbit still grows late in the second in some designs (peak_excursion_time_s in evaluations.csv), so the
#   objective is the peak excursion within the first second, as every peak metric of a drop; each design is
#   2 x (1 + 6) = 14 drops.
# Run time (measured, `time tdb run`): 16 s on the 2-core machine alone (49 s while it was shared): 36 robust designs
#   (504 drops), 38 nominal designs (76 drops), 3 sensitivity designs and the nominal optimum over the samples; a
#   rerun with the same -o replays the robust designs and takes 7 s (the nominal run's designs that are not among
#   them are simulated again).

study:
  name: robust_design
  kind: optimize
  description: "Minimize the worse peak excursion over the 3000 and 6000 r/min drops, worst case over contact friction 0.1-0.3 (raceway pressure <= 4200 MPa, s0 >= 1)"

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
  friction: 0.15                   # Table 1, COF between rotor and inner ring: the nominal value (uncertain below)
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
  design_variables:                # initial: the paper's design; bounds: studies/default_design.yaml
    - {key: tdb.radial_clearance, lower: 0.15 mm, upper: 0.5 mm, initial: 0.3 mm, scale: linear}
    - {key: tdb.support.radial_stiffness, lower: 1e7 N/m, upper: 8e9 N/m, initial: 8.335e8 N/m, scale: log}
    - {key: tdb.support.radial_damping, lower: 1e3 N*s/m, upper: 5e4 N*s/m, initial: 5e3 N*s/m, scale: log}
  objective: {terms: [{metric: peak_excursion_m, weight: 1}], aggregate: max}
  constraints:
    - {metric: peak_raceway_pressure_Pa, max: 4200e6}
    - {metric: min_static_safety, min: 1}
  uncertain:                       # robust design: every design judged on the same 6 friction samples
    parameters:
      - {key: contact.friction, lower: 0.1, upper: 0.3}
    samples: 6
    sampling: lhs
    seed: 1
    aggregate: worst               # of the objective and of each constraint over the samples
  optimizer: {algorithm: LN_COBYLA, max_evaluations: 100, xtol_rel: 1e-3, ftol_rel: 1e-4, feasibility_tolerance: 1e-3}
