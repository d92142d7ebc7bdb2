// The model parameters of a rotor drop onto the upper touchdown bearing (TDB), in SI units.
//
// Every default is the paper's value (Tables 1 and 2 of the paper the README names) or the
// physics brief's (docs/MODEL.md §9), with the reason beside it. Fields carry `// [unit] domain` comments. Values
// that are derived from others by default (ring inertia, static load rating, Hertz constant, heat split) are
// std::optional: empty means "derive it", and ResolveDerivedDefaults() fills them in with the stated formula.
#ifndef TDB_CORE_PARAMETERS_H_
#define TDB_CORE_PARAMETERS_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tdb {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRpm = 2.0 * kPi / 60.0;  // [rad/s] per r/min

enum class RotorConfiguration { kSinglePlane, kRigidRotor };
// The rotor's state when the magnetic bearings let go (docs/MODEL.md §17).
enum class RotorRelease {
  kAtRest,  // centred on the axis, untilted, no lateral motion
  kOrbit,   // rigid rotor: on the synchronous orbit the magnetic bearings held (the unbalance response)
};

struct RotorParameters {
  double mass = 3000.0;                 // [kg] > 0; paper Table 1
  double polar_inertia = 130.0;         // [kg*m^2] > 0; paper Table 1
  double eccentricity = 0.02e-3;        // [m] >= 0; mass-centre offset, paper Table 1 (G6.3)
  double drop_speed = 3000.0 * kRpm;    // [rad/s] >= 0; spin when the magnetic bearings let go (paper §3 case 1)
  // How the rotor moves (docs/MODEL.md §17): the paper's single plane (one TDB, no tilt), or a rigid rotor with
  // tilt on an upper TDB (ModelParameters::tdb, axial and radial load) and a lower one (lower_tdb, radial only).
  // The keys below are the rigid rotor's only.
  RotorConfiguration configuration = RotorConfiguration::kSinglePlane;
  // [kg*m^2] > 0; about a transverse axis through the mass centre. Default: an estimate for the paper's rotor
  // (3000 kg, I_p 130 kg*m^2): a solid cylinder of the same mass and polar inertia (radius 0.29 m), 1.6 m long
  double transverse_inertia = 700.0;
  double upper_tdb_height = 0.7;   // [m] of the upper TDB plane above the mass centre; estimate (1.4 m apart)
  double lower_tdb_height = -0.7;  // [m] < upper_tdb_height; of the lower TDB plane (below the centre: < 0); estimate
  double couple_unbalance = 0.0;        // [rad] [0, 0.1); chi, tilt of the principal axis from the geometric axis
  double couple_unbalance_phase = 0.0;  // [rad] its angle ahead of the static unbalance's (eccentricity)
  // the release (rigid rotor): at rest, or on a forward synchronous orbit of these radii at the two TDB planes
  // (each below its plane's radial clearance), the lower one's point `release_orbit_phase` ahead of the upper's
  // (0: cylindrical, pi: conical), the orbit's phase at the upper plane that of the static unbalance
  RotorRelease release = RotorRelease::kAtRest;
  double release_orbit_upper = 0.0;  // [m] >= 0
  double release_orbit_lower = 0.0;  // [m] >= 0
  double release_orbit_phase = 0.0;  // [rad]
};

// Ball set between inner and outer ring, linearized (docs/MODEL.md §4); the ball complement is not in the paper.
struct BallSetParameters {
  double radial_stiffness = 2e9;        // [N/m] > 0; docs/MODEL.md §9, linearized ball set
  double radial_damping = 1e3;          // [N*s/m] >= 0; docs/MODEL.md §9
  double axial_stiffness = 1e9;         // [N/m] > 0; docs/MODEL.md §9
  double axial_damping = 1e3;           // [N*s/m] >= 0; docs/MODEL.md §9
  int count = 45;                       // [-] >= 3; estimate: 71938AC (190x260x33) carries ~40-50 balls (docs/MODEL.md §4)
  double diameter = 12e-3;              // [m] > 0; estimate: 11-13 mm balls for this section (docs/MODEL.md §4)
  double contact_angle = 25.0 * kPi / 180.0;  // [rad] (0, pi/2); "AC" suffix = 25 deg (paper §2.1)
  // [N] > 0; basic static load rating C0 of one bearing; default: ISO 76 estimate from the complement.
  std::optional<double> static_load_rating;
  // [N/m^1.5] > 0; Hertzian load-deflection constant of the ball set for the thermally induced load
  // (paper §2.3); default: from the complement (Harris), see ResolveDerivedDefaults.
  std::optional<double> hertz_constant;
  // [-] (0.5, 1]; groove radius over ball diameter, r = f D_w, of the inner and outer raceway (the catalogue's
  // "osculation"); defaults: 0.52 and 0.53, the largest groove radii for which the f0 table of ISO 76:2006 and
  // the f_c table of ISO 281:2007 hold (docs/MODEL.md §12). Only the capacity checks use them.
  double inner_groove_curvature = 0.52;
  double outer_groove_curvature = 0.53;
  // [N] > 0; basic dynamic load rating C of one bearing (the catalogue's C); default: ISO 281 from the complement
  // and the groove curvatures. Only the damage indicator uses it.
  std::optional<double> dynamic_load_rating;
};
// How the bearings of the set are mounted (docs/MODEL.md §12); only the capacity checks use it.
enum class BearingArrangement {
  kFaceToFace,  // DF, "X": the pair of the paper's TDB (paper §2.1)
  kBackToBack,  // DB, "O"; without moment loads the rigid-ring model treats DB like DF
  kTandem,      // DT: both bearings carry thrust in the same direction and share it
};

// Outer ring to housing (the paper's Figure 2: K_r, C_r, K_a, C_a).
struct SupportParameters {
  double radial_stiffness = 8.335e8;    // [N/m] > 0; docs/MODEL.md §9: series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at 4000 r/min
  double radial_damping = 5e3;          // [N*s/m] >= 0; docs/MODEL.md §9
  double axial_stiffness = 1e9;         // [N/m] > 0; docs/MODEL.md §9
  double axial_damping = 3e5;           // [N*s/m] >= 0; docs/MODEL.md §9: axial bounce dies out after several impacts
};

enum class DragModel { kPalmgren, kConstantFriction };

// Bearing drag torque on the inner ring (docs/MODEL.md §4).
struct DragParameters {
  DragModel model = DragModel::kPalmgren;
  double friction = 0.0018;             // [-] >= 0; internal COF for constant_friction, paper Table 1
  double f0 = 2.0;                      // [-] >= 0; Palmgren lubrication factor: 2 grease single row, 3.3 oil bath
  double viscosity = 20e-6;             // [m^2/s] >= 0; lubricant kinematic viscosity, docs/MODEL.md §9 (grease-like)
  double regularization_speed = 1.0;    // [rad/s] > 0; width of the smooth sign of the drag torque at zero speed
};

struct TdbParameters {
  double bore_diameter = 190e-3;        // [m] > 0; inner-ring bore, paper Table 1
  double outer_diameter = 260e-3;       // [m] > bore; paper Table 1
  double width = 33e-3;                 // [m] > 0; paper Table 1
  double pitch_diameter = 225e-3;       // [m] in (bore, outer); 71938 pitch diameter, docs/MODEL.md §9
  double end_face_outer_diameter = 210e-3;  // [m] > bore; end-face annulus R_1..R_2 = 95..105 mm, docs/MODEL.md §9
  double radial_clearance = 0.3e-3;     // [m] > 0; h_b,r, paper Table 1
  double axial_clearance = 0.3e-3;      // [m] > 0; h_b,a, paper Table 1
  double inner_ring_mass = 1.19;        // [kg] > 0; paper Table 1
  double outer_ring_mass = 1.52;        // [kg] > 0; paper Table 1
  // [kg*m^2] > 0; default: thick ring m (R_1^2 + R_2^2)/2 between bore and end-face outer radius.
  std::optional<double> inner_ring_inertia;
  // [-] 1 or 2; ball bearings in the set: the paper's TDB is a pair of 71938AC (paper §2.1). The linearized ball
  // set (balls.radial_stiffness ...) is the whole set's; the capacity checks share the load over the bearings.
  int bearing_count = 2;
  BearingArrangement arrangement = BearingArrangement::kFaceToFace;  // of a pair (ignored for one bearing)
  // [N] >= 0; axial preload of the set (a DF/DB pair: the force with which the two press on each other at no
  // external load); default none: a touchdown bearing is usually mounted without preload
  double axial_preload = 0.0;
  BallSetParameters balls;
  SupportParameters support;
  DragParameters drag;
};

enum class ContactLaw { kHuntCrossley, kLankaraniNikravesh, kFlores, kLinear };
enum class SlipVelocityModel { kContactPoint, kPaperLiteral };

// One contact (radial: journal on bore; axial: rotor shoulder on the ring's upper end face).
struct ContactSurfaceParameters {
  double stiffness = 5e9;               // [N/m^n] > 0; K of F = K delta^n (...)
  double exponent = 1.0;                // [-] [1, 3]; n
  std::optional<double> kappa;          // [s/m] >= 0; Hunt-Crossley kappa; default: ContactParameters::kappa
  double damping = 0.0;                 // [N*s/m] >= 0; viscous c of the `linear` law only
};

struct ContactParameters {
  ContactLaw law = ContactLaw::kHuntCrossley;
  double friction = 0.15;               // [-] >= 0; mu rotor/inner ring, paper Table 1
  double kappa = 0.1;                   // [s/m] >= 0; middle of the paper's 0.08-0.2 (docs/MODEL.md §9)
  double restitution = 0.9;             // [-] (0, 1]; e for lankarani_nikravesh and flores
  ContactSurfaceParameters radial{5e9, 1.0, std::nullopt, 0.0};     // docs/MODEL.md §9: conformal line contact
  ContactSurfaceParameters axial{2.5e12, 1.5, std::nullopt, 0.0};   // docs/MODEL.md §9: ~5 um approach under m_r g
  SlipVelocityModel slip_velocity = SlipVelocityModel::kContactPoint;  // docs/MODEL.md §3
  bool end_face_in_plane_friction = true;  // in-plane part of the end-face friction (paper §2.2 integrals)
  double regularization_velocity = 1e-3;   // [m/s] > 0; half-width of the C1 cubic smooth sign of Coulomb friction
};

// Table 2 of the paper, plus literature values the paper leaves out (cited at each field).
struct MaterialParameters {
  double elastic_modulus;               // [Pa] > 0
  double poisson_ratio;                 // [-] [0, 0.5)
  double thermal_conductivity;          // [W/(m*K)] > 0
  double specific_heat;                 // [J/(kg*K)] > 0
  double density;                       // [kg/m^3] > 0; not in the paper: handbook value
  double thermal_expansion;             // [1/K] >= 0; not in the paper: handbook value
};

struct MaterialsParameters {
  // carbon steel rotor: paper Table 2; density and expansion: handbook values for plain carbon steel
  MaterialParameters rotor{210e9, 0.31, 50.0, 480.0, 7850.0, 11.7e-6};
  // GCr15 (SAE 52100) rings: paper Table 2; 7830 kg/m^3 and 11.5e-6 /K (docs/MODEL.md §5, handbook)
  MaterialParameters ring{219e9, 0.30, 40.0, 450.0, 7830.0, 11.5e-6};
  // Si3N4 balls: paper Table 2; 3200 kg/m^3 and 3.2e-6 /K (docs/MODEL.md §5, handbook)
  MaterialParameters ball{310e9, 0.269, 3.5, 800.0, 3200.0, 3.2e-6};
  // [Pa] > 0; allowable contact stress for the verdict; ISO 76 reference for hardened bearing steel in line
  // contact. Lower it for a soft (unhardened) journal.
  double allowable_contact_stress = 4.0e9;
  // [Pa] > 0; the largest Hertz pressure a ball may put on a raceway (the verdict): ISO 76 bases C0 of ball
  // bearings on 4200 MPa at the most heavily loaded contact
  double allowable_raceway_pressure = 4.2e9;
  // [Pa*m/s] > 0; the largest end-face pressure x sliding velocity (pV) the verdict accepts while the rotor's
  // shoulder rubs on the inner ring's end face; empty: not judged (no general value exists for a dry rub of
  // hardened steel: take it from the bearing maker or a rub test)
  std::optional<double> max_end_face_pv;
  // [W/m^2] > 0; the largest friction power per end-face area (mu p v) the verdict accepts; empty: not judged
  std::optional<double> max_end_face_power_density;
  // [-] > 0; the smallest static safety factor s0 = C0 / P0 the verdict accepts: ISO 76 and the catalogues ask
  // s0 >= 1 for normal demands (raise it to 1.5-2 where shock loads must leave no permanent deformation)
  double min_static_safety = 1.0;
};

// Fixed values for the paths of the heat network [K/W], where a study overrides the formula (ThermalNetwork
// documents each formula). Empty: computed from geometry, materials and, for convection, the surface speed.
struct ThermalResistanceOverrides {
  std::optional<double> rotor_ring;       // rotor journal to inner ring through the contact
  std::optional<double> ring_balls;       // inner ring to balls (ball/raceway contact constriction)
  std::optional<double> balls_outer;      // balls to outer ring
  std::optional<double> outer_housing;    // outer ring to housing through the fit
  std::optional<double> housing_ambient;  // housing to ambient air (natural convection)
  std::optional<double> rotor_shaft;      // journal region to the rest of the rotor (a 3000 kg sink at ambient)
  std::optional<double> rotor_ambient;    // journal surface to air (rotating cylinder)
  std::optional<double> ring_ambient;     // inner-ring faces to air (rotating)
};

struct ThermalParameters {
  bool enabled = true;                  // thermal network on/off (docs/MODEL.md §5)
  double ambient_temperature = 293.15;  // [K] > 0; 20 degC
  bool expansion_load = true;           // feed the thermally induced load F_th into the drag (paper §2.3)
  // [-] [0, 1]; share of the rubbing heat that goes into the inner ring; default: by thermal effusivity.
  std::optional<double> rubbing_heat_to_ring;
  // [-] [0, 1]; share of the bearing's drag heat that goes into the balls; default: by thermal effusivity.
  std::optional<double> bearing_heat_to_balls;
  double rotor_node_length = 33e-3;     // [m] > 0; axial length of the rotor's journal region node (bearing width)
  double housing_mass = 20.0;           // [kg] > 0; not in the paper: estimate for a steel bearing housing
  double housing_area = 0.15;           // [m^2] > 0; not in the paper: housing surface to air, estimate
  double housing_convection = 10.0;     // [W/(m^2*K)] >= 0; natural convection in still air (handbook 5-25)
  double contact_conductance = 5000.0;  // [W/(m^2*K)] > 0; steel-on-steel contact conductance (handbook 1e3-1e5)
  double ball_contact_radius = 0.5e-3;  // [m] > 0; radius of one ball/raceway contact patch, estimate at ~1 kN
  double runaway_temperature = 423.15;  // [K] > ambient; 150 degC: limit of dimensional stability of GCr15
  // [K] > ambient; the highest temperature the bearing's lubricant takes at the rings and balls: 120 degC, the
  // upper limit of a lithium-soap grease on mineral oil (grease makers give 110-130 degC; a high-temperature
  // grease, e.g. PFPE, allows 200 degC and more)
  double lubricant_max_temperature = 393.15;
  ThermalResistanceOverrides resistance;
};

// The radial gaps around the rotor that must not close (docs/MODEL.md §13), measured from the housing axis
// (the magnetic bearings' centre). Empty: not given, and the excursion verdict against it is not judged. The
// single-plane model moves the rotor without tilt, so its excursion is the same at every plane along it.
struct GapParameters {
  std::optional<double> magnetic_bearing_air_gap;  // [m] > 0; radial air gap of the magnetic bearings
  std::optional<double> seal_clearance;            // [m] > 0; radial clearance of the tightest seal
  std::optional<double> stator_clearance;          // [m] > 0; any other stator: motor air gap, sensor target
};
// The rotor's run-down after the drop (docs/MODEL.md §14): with the drive tripped, what brakes the rotor besides the
// touchdown bearing. The torques add up and act against the spin: M_brake(omega) = (M_c + c_v |omega| +
// c_w omega^2 + M_table(|omega|)) sgn(omega), with the smooth sign of width drag.regularization_speed at standstill.
// Defaults: none of them (the rotor runs down on the TDB alone: all its energy goes through the bearing, the
// conservative case for the TDB). Their work is not heat of the TDB (it is made elsewhere: drive, air, process).
struct BrakingParameters {
  double constant_torque = 0.0;       // [N*m] >= 0; speed-independent: seals, bearings of the drive, a brake
  double viscous_coefficient = 0.0;   // [N*m*s/rad] >= 0; c_v: eddy currents (motor, magnetic bearings' iron)
  double windage_coefficient = 0.0;   // [N*m*s^2/rad^2] >= 0; c_w: gas friction of the rotor (turbulent)
  // process load against speed: (speed [rad/s] >= 0, strictly ascending; torque [N*m] >= 0), linear between the
  // points, the end values held outside them; empty: none
  std::vector<std::pair<double, double>> torque_table;
};
struct EnvironmentParameters {
  double gravity = 9.81;                // [m/s^2] >= 0; along -z
};

// Everything that defines the physical system of one drop.
struct ModelParameters {
  RotorParameters rotor;
  TdbParameters tdb;
  // the lower touchdown bearing of the rigid rotor (rotor.configuration = rigid_rotor): radial load only, with its
  // own rings, ball set, support, drag and heat network; its axial clearance is never closed. The single-plane
  // model ignores it. Default: the paper's rig, a pair of 71938AC like the upper one (paper §2.1).
  TdbParameters lower_tdb;
  ContactParameters contact;
  MaterialsParameters materials;
  ThermalParameters thermal;
  GapParameters gaps;
  BrakingParameters braking;
  EnvironmentParameters environment;
};

// The model of the lower bearing's plane: `model` with its tdb replaced by lower_tdb (the contact, materials and
// heat network's settings shared).
ModelParameters LowerBearingModel(const ModelParameters& model);

// The braking torque magnitude [N*m] >= 0 at rotor speed |omega| (without the sign), and its derivative with
// respect to |omega| (docs/MODEL.md §14).
double BrakingTorqueMagnitude(const BrakingParameters& braking, double speed, double* derivative = nullptr);

// When a drop ends (docs/MODEL.md §14). Whichever comes first of this, the time limit simulation.duration and
// (unless at_runaway = continue) thermal runaway ends the run.
enum class RunUntil {
  kDuration,    // at simulation.duration
  kStandstill,  // when the rotor speed falls to simulation.standstill_speed
  kSpeed,       // when the rotor speed falls to simulation.end_speed
};
// What a run does when a ring or the balls reach thermal.runaway_temperature.
enum class AtRunaway {
  kSeize,     // the drop ends there: the bearing is taken as seized (end state thermal_runaway)
  kContinue,  // it goes on; every value past the first limit is marked as outside the model's validity
};
// How the equations are integrated in time (docs/MODEL.md §14).
enum class TimeIntegration {
  kAuto,        // full for a drop of at most 2 s to its duration; multiscale otherwise
  kFull,        // every whirl period resolved for the whole drop
  kMultiscale,  // the slow states (rotor speed, temperatures) sped up over a steady whirl (seamless multiscale)
};

// How to integrate and summarize one drop.
struct SimulationOptions {
  double duration = 1.0;                // [s] > 0; simulated time after the magnetic bearings let go
  double output_interval = 1e-4;        // [s] > 0, <= duration; grid of the time series (dense output)
  // [-] (0, 1e-2]; CVODES rtol; absolute tolerances scale from it. 1e-4 from the convergence study: against
  // 1e-6 every headline metric of both paper cases moves < 0.2 % (README, "Numerics").
  double relative_tolerance = 1e-4;
  double settle_fraction = 0.2;         // [-] (0, 1]; last part of the run over which settled metrics are taken
  long max_steps = 5000000;             // [-] > 0; integrator step budget for the whole run
  // [-] (0, 1]; the run stops when the energy audit's residual (docs/MODEL.md §6) passes it: past that the
  // integration no longer follows the equations. Empty: EnergyResidualLimit's default.
  std::optional<double> max_energy_residual;

  // the whole drop (docs/MODEL.md §14); `duration` above is then the time limit
  RunUntil until = RunUntil::kDuration;
  double standstill_speed = 10.0 * kRpm;  // [rad/s] > 0; until: standstill ends at or below this rotor speed
  std::optional<double> end_speed;         // [rad/s] > 0; until: speed ends at or below this (required then)
  AtRunaway at_runaway = AtRunaway::kSeize;
  TimeIntegration integration = TimeIntegration::kAuto;
  // [-] (0, 0.1]; multiscale: the largest relative change of the rotor speed, and of the thermally induced load
  // against the bearing load, that one averaging window of the sped-up slow states may see (the lag of the whirl
  // behind them); 1 % keeps the validation drops of docs/MODEL.md §14.3 within 2 % of the full integration (they
  // hold at 2 % as well)
  double multiscale_tolerance = 1e-2;
  double max_speedup = 1e4;               // [-] >= 1; multiscale: the largest speed-up of the slow states
  // [s] > 0; the impact phase written at full resolution (output_interval); after it, and outside the windows
  // around transitions, the time series is written as envelopes (value, min, max) over `envelope_interval`
  double full_resolution_time = 1.0;
  // [s] >= output_interval; width of one envelope row; empty: duration / 5000 (a 400 s drop: 0.08 s rows)
  std::optional<double> envelope_interval;
};

// The residual limit in force: the option, or max(1e-4, 0.1 rtol). At the default tolerance the paper's drops
// close the audit to 1e-7; 1e-4 leaves a factor of 1000 (the residual grows with the tolerance: 8e-5 at 1e-3).
double EnergyResidualLimit(const SimulationOptions& options);

// A problem with a parameter set: the dotted key of the study file (e.g. "tdb.radial_clearance") and what is
// wrong, with the value and the rule, so that the edge can point at the line of the study file.
struct ParameterProblem {
  std::string key;
  std::string message;
};

// Cross-field and physical-feasibility checks (ranges of single keys are checked at the edge as well, but the
// core never trusts its caller). Returns the first problem found, or nothing.
std::optional<ParameterProblem> FindProblem(const ModelParameters& model);
std::optional<ParameterProblem> FindProblem(const SimulationOptions& options);
// The rules between a model and how it is run (after both checks above): a run to standstill or to a speed must
// start above it (rotor.drop_speed).
std::optional<ParameterProblem> FindRunProblem(const ModelParameters& model, const SimulationOptions& options);

// Derived geometry used by the mechanics and the metrics.
double JournalRadius(const TdbParameters& tdb);       // [m] R_r = bore/2 - c_r (paper §4: R_1 = R_r + h_b,r)
double EndFaceInnerRadius(const TdbParameters& tdb);  // [m] R_1 = bore/2
double EndFaceOuterRadius(const TdbParameters& tdb);  // [m] R_2 = end-face outer diameter / 2

// f0 of ISO 76:2006's table for radial and angular contact groove ball bearings, gamma = D_w cos(alpha) / D_pw,
// linear between the tabulated points 0, 0.01, ..., 0.40 (14.7 at 0 rising by 0.2 per 0.01 to 16.5 at 0.09,
// then falling to 9.4 at 0.40); clamped to the end values outside [0, 0.40].
double Iso76F0(double gamma);

// Fill every empty optional with its derived default (formulas documented in parameters.cc).
ModelParameters ResolveDerivedDefaults(const ModelParameters& model);

}  // namespace tdb

#endif  // TDB_CORE_PARAMETERS_H_
