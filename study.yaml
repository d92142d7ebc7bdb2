# A tdb study, written by `tdb init`: every model key at its default, grouped by section.
# Change what your case needs and delete the rest: a key left out keeps its default.
# A bare number is SI; a string "<number> <unit>" converts, e.g. 0.3 mm, 3000 rpm, 190 mm, 8.335e8 N/m.
# Values are in engineering units (rpm, mm, deg, degC, GPa); each comment's [unit] is the SI unit that a
# bare number is read in. Units: m, mm, um, s, ms, kg, g, N, kN, N*m, kN*m, N*m*s/rad, N*m/rpm, N*m*s^2/rad^2, N*m/rpm^2, N/m, N/mm, N/m^1.5, N/mm^1.5, N*s/m, rad, deg, rad/s, rpm, r/min, Hz, m/s, mm/s, m/s^2, Pa, MPa, GPa, K, degC, W/(m*K), J/(kg*K), 1/K, kg/m^3, kg*m^2, m^2/s, mm^2/s, s/m, m^2, mm^2, W/(m^2*K), K/W, W/m^2, kW/m^2, MW/m^2, Pa*m/s, MPa*m/s.
# A key at `derived` is computed from the others (the comment says how) unless you give a number.
# `tdb check FILE` validates it and prints the effective study; `tdb run FILE` runs it.

study:                                      # what this study is
  name: "study"                             # the run writes to runs/<name>/ unless -o says otherwise
  kind: calibrate                           # [simulate | sweep | optimize | calibrate] what the study does; calibrate: model keys fitted to measured drops
  description: ""                           # free text

rotor:                                      # the rigid rotor that drops (paper Table 1)
  mass: 3000                                # [kg] rotor mass; paper Table 1 (default 3000)
  polar_inertia: 130                        # [kg*m^2] rotor polar moment of inertia; paper Table 1 (default 130)
  eccentricity: 0.02 mm                     # [m] mass-centre offset from the journal axis; paper Table 1 (G6.3) (default 0.02 mm)
  drop_speed: 3000 rpm                      # [rad/s] rotor spin when the magnetic bearings let go; paper §3 case 1 (3000 r/min) (default 3000 rpm)

tdb:                                        # the upper touchdown bearing: a pair of 71938AC hybrid angular-contact ball bearings
  bore_diameter: 190 mm                     # [m] inner-ring bore; paper Table 1 (default 190 mm)
  outer_diameter: 260 mm                    # [m] outer-ring outer diameter, larger than the bore; paper Table 1 (default 260 mm)
  width: 33 mm                              # [m] bearing width; paper Table 1 (default 33 mm)
  pitch_diameter: 225 mm                    # [m] ball pitch diameter d_m, between bore and outer diameter; 71938 pitch diameter, docs/MODEL.md §9 (default 225 mm)
  end_face_outer_diameter: 210 mm           # [m] outer diameter of the inner ring's end-face annulus (R_2), larger than the bore and at most the outer diameter; R_1..R_2 = 95..105 mm, docs/MODEL.md §9 (default 210 mm)
  radial_clearance: 0.3 mm                  # [m] radial drop clearance h_b,r between journal and bore; paper Table 1 (default 0.3 mm)
  axial_clearance: 0.3 mm                   # [m] axial drop clearance h_b,a (the rotor falls this far before it first touches the end face); paper Table 1 (default 0.3 mm)
  inner_ring_mass: 1.19                     # [kg] inner-ring mass; paper Table 1 (default 1.19)
  outer_ring_mass: 1.52                     # [kg] outer-ring mass; paper Table 1 (default 1.52)
  inner_ring_inertia: derived               # [kg*m^2] inner-ring polar moment of inertia J_b (default: derived: thick ring m (R_1^2 + R_2^2)/2 between bore and end-face outer radius)
  bearing_count: 2                          # [-] ball bearings in the set; the paper's TDB is a pair of 71938AC (paper §2.1); the linearized ball-set keys are the whole set's (default 2)
  arrangement: face_to_face                 # [face_to_face | back_to_back | tandem] mounting of a pair: face_to_face (DF, X; the paper's), back_to_back (DB, O), tandem (DT) (default face_to_face)
  axial_preload: 0 kN                       # [N] axial preload of the set; default none: a touchdown bearing is usually mounted without (default 0 kN)
  balls:                                    # ball set between inner and outer ring, linearized (docs/MODEL.md §4)
    radial_stiffness: 2000000000            # [N/m] ball-set radial stiffness K_b, linearized; docs/MODEL.md §9 (default 2000000000)
    radial_damping: 1000                    # [N*s/m] ball-set radial damping C_b; docs/MODEL.md §9 (default 1000)
    axial_stiffness: 1000000000             # [N/m] ball-set axial stiffness, linearized; docs/MODEL.md §9 (default 1000000000)
    axial_damping: 1000                     # [N*s/m] ball-set axial damping; docs/MODEL.md §9 (default 1000)
    count: 45                               # [-] number of balls Z; estimate: a 71938AC (190x260x33) carries ~40-50 balls (docs/MODEL.md §4) (default 45)
    diameter: 12 mm                         # [m] ball diameter D_w, below the ring section; estimate: 11-13 mm balls for this section (docs/MODEL.md §4) (default 12 mm)
    contact_angle: 25 deg                   # [rad] contact angle alpha; the 'AC' suffix means 25 deg (paper §2.1) (default 25 deg)
    static_load_rating: derived             # [N] basic static load rating C0 of one bearing (for the Palmgren load term) (default: derived: ISO 76 estimate C0 = f0 Z D_w^2 cos(alpha) from the ball complement)
    hertz_constant: derived                 # [N/m^1.5] Hertzian load-deflection constant of the ball set for the thermally induced load (paper §2.3) (default: derived: from the ball complement (Palmgren point contact, scaled to the hybrid pair's E*))
    inner_groove_curvature: 0.52            # [-] inner groove radius over ball diameter f_i; 0.52: the largest for which ISO 76's and ISO 281's tables hold (default 0.52)
    outer_groove_curvature: 0.53            # [-] outer groove radius over ball diameter f_o; 0.53: the largest for which ISO 76's and ISO 281's tables hold (default 0.53)
    dynamic_load_rating: derived            # [N] basic dynamic load rating C of one bearing (the damage indicator) (default: derived: ISO 281 estimate C = b_m f_c (cos alpha)^0.7 Z^(2/3) D_w^1.8 from the ball complement)
  support:                                  # outer ring to housing (the paper's Figure 2: K_r, C_r, K_a, C_a)
    radial_stiffness: 833500000             # [N/m] support radial stiffness K_r; docs/MODEL.md §9: series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at 4000 r/min (default 833500000)
    radial_damping: 5000                    # [N*s/m] support radial damping C_r; docs/MODEL.md §9 (default 5000)
    axial_stiffness: 1000000000             # [N/m] support axial stiffness K_a; docs/MODEL.md §9 (default 1000000000)
    axial_damping: 300000                   # [N*s/m] support axial damping C_a; docs/MODEL.md §9: the axial bounce dies out after several impacts (default 300000)
  drag:                                     # bearing drag torque on the inner ring (docs/MODEL.md §4)
    model: palmgren                         # [palmgren | constant_friction] bearing drag torque law on the inner ring (docs/MODEL.md §4) (default palmgren)
    friction: 0.0018                        # [-] bearing internal COF mu_b of the constant_friction law; paper Table 1 (default 0.0018)
    f0: 2                                   # [-] Palmgren lubrication factor f0: 2 grease single row, 3.3 oil bath (default 2)
    viscosity: 20 mm^2/s                    # [m^2/s] lubricant kinematic viscosity nu; docs/MODEL.md §9 (grease-like) (default 20 mm^2/s)
    regularization_speed: 1                 # [rad/s] width of the smooth sign of the drag torque at zero speed (default 1)

contact:                                    # rotor on inner ring: normal force law (docs/MODEL.md §2) and friction (docs/MODEL.md §3)
  law: hunt_crossley                        # [hunt_crossley | lankarani_nikravesh | flores | linear] normal contact force law (docs/MODEL.md §2); hunt_crossley is the paper's (default hunt_crossley)
  friction: 0.15                            # [-] Coulomb friction coefficient mu between rotor and inner ring; paper Table 1 (default 0.15)
  kappa: 0.1                                # [s/m] Hunt-Crossley damping factor kappa of both contacts; middle of the paper's 0.08-0.2 (docs/MODEL.md §9) (default 0.1)
  restitution: 0.9                          # [-] coefficient of restitution e of lankarani_nikravesh and flores (default 0.9)
  slip_velocity: contact_point              # [contact_point | paper_literal] contact_point: both surface velocities at the contact point (docs/MODEL.md §3); paper_literal: the paper's V_r, V_b (default contact_point)
  end_face_in_plane_friction: true          # [true | false] in-plane part of the end-face friction (paper §2.2 integrals) (default true)
  regularization_velocity: 0.001            # [m/s] half-width of the C1 cubic smooth sign of Coulomb friction (default 0.001)
  radial:                                   # journal on the inner-ring bore
    stiffness: 5000000000                   # [N/m^n] K of F = K delta^n, journal on bore; docs/MODEL.md §9: conformal line contact (default 5000000000)
    exponent: 1                             # [-] n of F = K delta^n, journal on bore; docs/MODEL.md §9: conformal line contact (default 1)
    kappa: derived                          # [s/m] Hunt-Crossley kappa of the radial contact (default: derived: contact.kappa)
    damping: 0                              # [N*s/m] viscous damping c of the linear law only (default 0)
  axial:                                    # rotor shoulder on the inner ring's upper end face
    stiffness: 2500000000000                # [N/m^n] K of F = K delta^n, rotor shoulder on the end face; docs/MODEL.md §9: ~5 um approach under m_r g (default 2500000000000)
    exponent: 1.5                           # [-] n of F = K delta^n, rotor shoulder on the end face; docs/MODEL.md §9: ~5 um approach under m_r g (default 1.5)
    kappa: derived                          # [s/m] Hunt-Crossley kappa of the axial contact (default: derived: contact.kappa)
    damping: 0                              # [N*s/m] viscous damping c of the linear law only (default 0)

materials:                                  # paper Table 2, plus the handbook values it leaves out
  rotor:                                    # carbon steel
    elastic_modulus: 210 GPa                # [Pa] rotor (carbon steel) elastic modulus E; paper Table 2 (default 210 GPa)
    poisson_ratio: 0.31                     # [-] rotor (carbon steel) Poisson's ratio; paper Table 2 (default 0.31)
    thermal_conductivity: 50                # [W/(m*K)] rotor (carbon steel) thermal conductivity; paper Table 2 (default 50)
    specific_heat: 480                      # [J/(kg*K)] rotor (carbon steel) specific heat capacity; paper Table 2 (default 480)
    density: 7850                           # [kg/m^3] rotor (carbon steel) density; not in the paper: handbook value for plain carbon steel (default 7850)
    thermal_expansion: 1.17e-05             # [1/K] rotor (carbon steel) linear thermal expansion coefficient; not in the paper: handbook value for plain carbon steel (default 1.17e-05)
  ring:                                     # GCr15 (SAE 52100) bearing steel
    elastic_modulus: 219 GPa                # [Pa] rings (GCr15, SAE 52100) elastic modulus E; paper Table 2 (default 219 GPa)
    poisson_ratio: 0.3                      # [-] rings (GCr15, SAE 52100) Poisson's ratio; paper Table 2 (default 0.3)
    thermal_conductivity: 40                # [W/(m*K)] rings (GCr15, SAE 52100) thermal conductivity; paper Table 2 (default 40)
    specific_heat: 450                      # [J/(kg*K)] rings (GCr15, SAE 52100) specific heat capacity; paper Table 2 (default 450)
    density: 7830                           # [kg/m^3] rings (GCr15, SAE 52100) density; not in the paper: handbook value (docs/MODEL.md §5) (default 7830)
    thermal_expansion: 1.15e-05             # [1/K] rings (GCr15, SAE 52100) linear thermal expansion coefficient; not in the paper: handbook value (docs/MODEL.md §5) (default 1.15e-05)
  ball:                                     # Si3N4 ceramic
    elastic_modulus: 310 GPa                # [Pa] balls (Si3N4) elastic modulus E; paper Table 2 (default 310 GPa)
    poisson_ratio: 0.269                    # [-] balls (Si3N4) Poisson's ratio; paper Table 2 (default 0.269)
    thermal_conductivity: 3.5               # [W/(m*K)] balls (Si3N4) thermal conductivity; paper Table 2 (default 3.5)
    specific_heat: 800                      # [J/(kg*K)] balls (Si3N4) specific heat capacity; paper Table 2 (default 800)
    density: 3200                           # [kg/m^3] balls (Si3N4) density; not in the paper: handbook value (docs/MODEL.md §5) (default 3200)
    thermal_expansion: 3.2e-06              # [1/K] balls (Si3N4) linear thermal expansion coefficient; not in the paper: handbook value (docs/MODEL.md §5) (default 3.2e-06)
  allowable_contact_stress: 4000 MPa        # [Pa] allowable contact stress for the verdict; ISO 76 reference for hardened bearing steel in line contact (lower it for a soft journal) (default 4000 MPa)
  allowable_raceway_pressure: 4200 MPa      # [Pa] largest Hertz pressure of a ball on a raceway for the verdict; ISO 76 bases C0 of ball bearings on 4200 MPa (default 4200 MPa)
  max_end_face_pv: none                     # [W/m^2] largest end-face pressure x sliding speed (pV) while the shoulder rubs (default none: not judged: no general value exists for a dry rub of hardened steel; take it from the bearing maker or a rub test)
  max_end_face_power_density: none          # [W/m^2] largest friction power per end-face area (mu p v) (default none: not judged: take it from the bearing maker or a rub test)
  min_static_safety: 1                      # [-] smallest static safety s0 = C0/P0 for the verdict; ISO 76 and catalogues: 1 for normal demands, 1.5-2 against shock loads (default 1)

thermal:                                    # thermal network (docs/MODEL.md §5)
  enabled: true                             # [true | false] thermal network on/off (docs/MODEL.md §5) (default true)
  ambient_temperature: 20 degC              # [K] ambient and initial temperature; 20 degC (default 20 degC)
  expansion_load: true                      # [true | false] feed the thermally induced load F_th into the drag (paper §2.3) (default true)
  rubbing_heat_to_ring: derived             # [-] share of the rubbing heat that goes into the inner ring (default: derived: by thermal effusivity sqrt(k rho c_p) of ring and rotor (Blok's partition))
  bearing_heat_to_balls: derived            # [-] share of the bearing's drag heat that goes into the balls (default: derived: by thermal effusivity of Si3N4 ball against GCr15 race (Blok's partition))
  rotor_node_length: 33 mm                  # [m] axial length of the rotor's journal-region node; the bearing width (default 33 mm)
  housing_mass: 20                          # [kg] bearing housing mass; not in the paper: estimate for a steel housing (default 20)
  housing_area: 0.15                        # [m^2] housing surface to air; not in the paper: estimate (default 0.15)
  housing_convection: 10                    # [W/(m^2*K)] natural convection coefficient of the housing in still air (handbook 5-25) (default 10)
  contact_conductance: 5000                 # [W/(m^2*K)] steel-on-steel contact conductance (handbook 1e3-1e5) (default 5000)
  ball_contact_radius: 0.5 mm               # [m] radius of one ball/raceway contact patch; estimate at ~1 kN (default 0.5 mm)
  runaway_temperature: 150 degC             # [K] temperature that reports thermal runaway, above the ambient; 150 degC: limit of dimensional stability of GCr15 (default 150 degC)
  lubricant_max_temperature: 120 degC       # [K] highest temperature of the lubricated rings and balls; 120 degC: lithium-soap grease on mineral oil (makers give 110-130 degC; PFPE greases 200 degC and more) (default 120 degC)
  resistance:                               # fixed values for the paths of the heat network, where a study overrides the formula
    rotor_ring: derived                     # [K/W] thermal resistance of the path rotor journal to inner ring through the contact (default: derived: by the thermal network from geometry and materials (docs/MODEL.md §5))
    ring_balls: derived                     # [K/W] thermal resistance of the path inner ring to balls (ball/raceway constriction) (default: derived: by the thermal network from geometry and materials (docs/MODEL.md §5))
    balls_outer: derived                    # [K/W] thermal resistance of the path balls to outer ring (default: derived: by the thermal network from geometry and materials (docs/MODEL.md §5))
    outer_housing: derived                  # [K/W] thermal resistance of the path outer ring to housing through the fit (default: derived: by the thermal network from geometry and materials (docs/MODEL.md §5))
    housing_ambient: derived                # [K/W] thermal resistance of the path housing to ambient air (natural convection) (default: derived: by the thermal network from geometry and materials (docs/MODEL.md §5))
    rotor_shaft: derived                    # [K/W] thermal resistance of the path journal region to the rest of the rotor (a 3000 kg sink at ambient) (default: derived: by the thermal network from geometry and materials (docs/MODEL.md §5))
    rotor_ambient: derived                  # [K/W] thermal resistance of the path journal surface to air (rotating cylinder) (default: derived: by the thermal network from geometry and the surface speed (docs/MODEL.md §5))
    ring_ambient: derived                   # [K/W] thermal resistance of the path inner-ring faces to air (rotating) (default: derived: by the thermal network from geometry and the surface speed (docs/MODEL.md §5))

gaps:                                       # radial gaps around the rotor that must not close, from the housing axis (docs/MODEL.md §13)
  magnetic_bearing_air_gap: none            # [m] radial air gap of the magnetic bearings, from the housing axis (typically about twice the touchdown clearance) (default none: not given: the excursion against it is not judged)
  seal_clearance: none                      # [m] radial clearance of the tightest seal, from the housing axis (default none: not given: the excursion against it is not judged)
  stator_clearance: none                    # [m] radial clearance of any other stator (motor air gap, sensor), from the housing axis (default none: not given: the excursion against it is not judged)

braking:                                    # what brakes the rotor in its run-down besides the TDB, drive tripped (docs/MODEL.md §14)
  constant_torque: 0                        # [N*m] speed-independent braking torque M_c on the rotor: seals, the drive's own bearings, hysteresis in the motor iron, a mechanical brake; default 0: the TDB alone brakes the rotor, the conservative case (default 0)
  viscous_coefficient: 0                    # [N*m*s/rad] c_v of the braking torque c_v |omega|: eddy currents in the iron of an open-circuit permanent-magnet motor or bearing; default 0 (conservative) (default 0)
  windage_coefficient: 0                    # [N*m*s^2/rad^2] c_w of the braking torque c_w omega^2: turbulent gas friction of the rotor (docs/MODEL.md §14 estimates it for the paper's rotor in air); default 0: in vacuum, or the conservative case (default 0)
  torque_table: []                          # [[rad/s, N*m]] process load on the rotor against its speed, [[speed, torque], ...] with speeds strictly ascending: linear between the rows, the end values held beyond them, added to the other braking terms (e.g. a compressor's aerodynamic load) (default []: no process load)

environment:                                # surroundings of the machine
  gravity: 9.81                             # [m/s^2] gravitational acceleration, along -z (default 9.81)

simulation:                                 # integration and summary of one drop
  duration: 1                               # [s] simulated time after the magnetic bearings let go (default 1)
  output_interval: 0.0001                   # [s] time step of the time series (dense output), at most the duration (default 0.0001)
  relative_tolerance: 0.0001                # [-] CVODES relative tolerance; absolute tolerances scale from it (default 0.0001)
  settle_fraction: 0.2                      # [-] last part of the run over which the settled metrics are taken (default 0.2)
  max_steps: 5000000                        # [-] integrator step budget for the whole run (default 5000000)
  max_energy_residual: derived              # [-] the run stops when the energy audit's residual passes it (docs/MODEL.md §6) (default: derived: max(1e-4, 0.1 relative_tolerance))
  until: duration                           # [duration | standstill | speed] what ends the drop besides the time limit simulation.duration and thermal runaway: duration (only the limit; the default, as before), standstill (simulation.standstill_speed), speed (simulation.end_speed) (default duration)
  standstill_speed: 10 rpm                  # [rad/s] until: standstill ends the drop when the rotor spin falls to this; 10 r/min: the rotor turns once in 6 s, the bearing no longer heats (default 10 rpm)
  end_speed: none                           # [rad/s] until: speed ends the drop when the rotor spin falls to this (e.g. where the magnetic bearings may catch the rotor again) (default none: required with until: speed, unused otherwise)
  at_runaway: seize                         # [seize | continue] when a ring or the balls reach thermal.runaway_temperature: seize ends the drop there (the bearing is taken as seized; end state thermal_runaway), continue goes on with every value past the first temperature limit marked outside the model's validity (default seize)
  integration: auto                         # [auto | full | multiscale] auto: full for a drop of at most 2 s, multiscale beyond; full: every whirl period resolved; multiscale: the slow states (speeds, temperatures) sped up over a steady whirl (docs/MODEL.md §14.3) (default auto)
  multiscale_tolerance: 0.01                # [-] multiscale: the largest relative change of the rotor speed and of the thermally induced load over one averaging window; 1 %: keeps the validation drops of docs/MODEL.md §14.3 within 2 % of full (default 0.01)
  max_speedup: 10000                        # [-] multiscale: the largest factor by which the slow states are sped up over the whirl (default 10000)
  full_resolution_time: 1                   # [s] the impact phase written at output_interval; after it, outside the windows around transitions, the time series is written as envelopes (value, min, max) over envelope_interval (default 1)
  envelope_interval: derived                # [s] width of one envelope row of a long drop's time series, at least output_interval (default: derived: duration / 5000 (a 400 s drop: 0.08 s rows))

# The calibration: which model keys to fit to which measured drops. The sections above are the base model and
# hold the values that are not fitted; each fitted key starts at `initial`.
calibrate:
  drops:                                     # one entry per measured drop (a CSV file); fitted jointly
    - file: data/drop_ca0.2mm.csv            # relative to this study file; '#' comment lines at the top are allowed
      set: {tdb.axial_clearance: 0.2 mm}     # the scenario it was measured at (any model keys)
      columns:                               # channel -> CSV column, its unit, and a sensor offset to subtract
        t: {column: time, unit: ms}          # the time column: strictly increasing, t = 0 at the release
        z: {column: z_um, unit: um, offset: 0 um}
        axial_force: {column: Fa_kN, unit: kN}
      # name: ca02                           # optional: the drop's name in messages and the report (default: the file's)
      # duration: 60 ms                      # simulated time; default: the recording's length (its last sample)
      # estimate_time_offset: true           # fit the recording's trigger delay (its sample at t is the model at
      # time_offset_bound: 2 ms              #   t + delay), |delay| <= the bound (default 2 ms)
  parameters:                                # the fitted keys: any numeric model key, bounds in its units
    - {key: contact.kappa, lower: 0.01 s/m, upper: 1 s/m, initial: 0.3 s/m}
    - {key: tdb.support.axial_stiffness, lower: 1e8 N/m, upper: 1e10 N/m, initial: 3e9 N/m, scale: log}
  time_series:                               # (simulated - measured) / sigma at every sample in [from, until]
    - {channel: z, sigma: 1 um, until: 60 ms, estimate_offset: true}           # sigma: the sensor noise
    - {channel: axial_force, sigma: 200 N, until: 60 ms, estimate_offset: true}
    # - {channel: z, sigma: 1 um, estimate_gain: true, windows: {ca02: [0 ms, 40 ms], 1: [5 ms, 60 ms]}}
    #   estimate_gain: one sensor gain per channel for every drop; windows: a drop's own [from, until] (by name or index)
  features:                                  # first_axial_impact_time, peak_axial_force, bounce_times,
    - {kind: first_axial_impact_time, sigma: 0.05 ms}   # ring_spinup_time, settled_whirl_speed, settled_orbit_radius
  loss: {kind: none}                         # none | huber | cauchy (with scale: in sigmas) against outliers
  max_iterations: 30                         # Levenberg-Marquardt iterations
  relative_tolerance: 1e-6                   # integrator tolerance of every fitted simulation (smooth differences)
