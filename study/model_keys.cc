#include "study/model_keys.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

namespace tdb::study {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// the field reached from the root by a chain of pointers to members: ((p.*m1).*m2).*m3
template <typename Root, typename... Members>
auto& Member(Root& root, Members... members) {
  return (root .* ... .* members);
}

// How one field reads and writes as a KeyValue; the kind follows from the field's C++ type.
struct Accessor {
  ValueKind kind;
  Range type_limits;  // integers: what the C++ type holds (and a double represents exactly)
  std::function<KeyValue(const StudyParameters&)> get;
  std::function<void(StudyParameters&, KeyValue)> set;
};

template <typename... Members>
Accessor Field(Members... members) {
  using T = std::decay_t<decltype(Member(std::declval<StudyParameters&>(), members...))>;
  Accessor accessor;
  accessor.get = [=](const StudyParameters& p) -> KeyValue {
    const T& value = Member(p, members...);
    if constexpr (std::is_same_v<T, std::optional<double>>) {
      return value;
    } else if constexpr (std::is_enum_v<T>) {
      return static_cast<double>(static_cast<int>(value));
    } else {
      return static_cast<double>(value);
    }
  };
  accessor.set = [=](StudyParameters& p, KeyValue value) {
    T& field = Member(p, members...);
    if constexpr (std::is_same_v<T, std::optional<double>>) {
      field = value;
    } else if constexpr (std::is_enum_v<T>) {
      field = static_cast<T>(static_cast<int>(value.value()));
    } else if constexpr (std::is_same_v<T, bool>) {
      field = value.value() != 0.0;
    } else {
      field = static_cast<T>(value.value());
    }
  };
  if constexpr (std::is_same_v<T, std::optional<double>>) {
    accessor.kind = ValueKind::kDerivedNumber;
  } else if constexpr (std::is_enum_v<T>) {
    accessor.kind = ValueKind::kEnum;
  } else if constexpr (std::is_same_v<T, bool>) {
    accessor.kind = ValueKind::kBool;
  } else if constexpr (std::is_integral_v<T>) {
    accessor.kind = ValueKind::kInteger;
    constexpr double kExactInDouble = 9007199254740992.0;  // 2^53
    accessor.type_limits = {std::max(static_cast<double>(std::numeric_limits<T>::min()), -kExactInDouble), false,
                            std::min(static_cast<double>(std::numeric_limits<T>::max()), kExactInDouble), false, {}};
  } else {
    static_assert(std::is_same_v<T, double>, "a registered field is double, integer, bool, enum or optional");
    accessor.kind = ValueKind::kNumber;
  }
  return accessor;
}

Range Above(double low) { return {low, true, kInfinity, true, {}}; }
Range AtLeast(double low) { return {low, false, kInfinity, true, {}}; }
Range Between(double low, bool low_open, double high, bool high_open, std::string text = {}) {
  return {low, low_open, high, high_open, std::move(text)};
}
Range Anything() { return {}; }

KeySpec Key(std::string key, Accessor accessor, Dimension dimension, Range range, std::string meaning) {
  KeySpec spec;
  spec.key = std::move(key);
  spec.kind = accessor.kind;
  spec.dimension = dimension;
  spec.range = std::move(range);
  if (accessor.kind == ValueKind::kInteger) {
    // an integer key is also bounded by what its C++ type holds
    if (accessor.type_limits.low > spec.range.low) spec.range.low = accessor.type_limits.low, spec.range.low_open = false;
    if (accessor.type_limits.high < spec.range.high)
      spec.range.high = accessor.type_limits.high, spec.range.high_open = false;
  }
  spec.meaning = std::move(meaning);
  spec.get = std::move(accessor.get);
  spec.set = std::move(accessor.set);
  return spec;
}

KeySpec Flag(std::string key, Accessor accessor, std::string meaning) {
  return Key(std::move(key), std::move(accessor), Dimension::kDimensionless, Anything(), std::move(meaning));
}

KeySpec Choice(std::string key, Accessor accessor, std::vector<std::string> names, std::string meaning) {
  KeySpec spec = Key(std::move(key), std::move(accessor), Dimension::kDimensionless, Anything(), std::move(meaning));
  spec.enum_names = std::move(names);
  return spec;
}

KeySpec Derived(std::string key, Accessor accessor, Dimension dimension, Range range, std::string meaning,
                std::string derived) {
  KeySpec spec = Key(std::move(key), std::move(accessor), dimension, std::move(range), std::move(meaning));
  spec.derived = std::move(derived);
  return spec;
}

// A number a study may leave out (`none`): what depends on it is not judged, and `none_means` says so.
KeySpec NotGiven(std::string key, Accessor accessor, Dimension dimension, Range range, std::string meaning,
                 std::string none_means) {
  KeySpec spec = Derived(std::move(key), std::move(accessor), dimension, std::move(range), std::move(meaning),
                         std::move(none_means));
  spec.kind = ValueKind::kOptionalNumber;
  return spec;
}

KeySpec WithRelated(KeySpec spec, std::vector<std::string> related) {
  spec.related = std::move(related);
  return spec;
}

using P = StudyParameters;
using M = ModelParameters;

void AddMaterialKeys(std::vector<KeySpec>* keys) {
  struct Material {
    const char* name;
    MaterialParameters MaterialsParameters::*member;
    const char* what;
    const char* handbook;  // where density and expansion come from (the paper's Table 2 has neither)
  };
  const Material materials[] = {
      {"rotor", &MaterialsParameters::rotor, "rotor (carbon steel)", "handbook value for plain carbon steel"},
      {"ring", &MaterialsParameters::ring, "rings (GCr15, SAE 52100)", "handbook value (docs/MODEL.md §5)"},
      {"ball", &MaterialsParameters::ball, "balls (Si3N4)", "handbook value (docs/MODEL.md §5)"},
  };
  for (const Material& m : materials) {
    const std::string prefix = std::string("materials.") + m.name + ".";
    const std::string what = m.what;
    auto field = [&](double MaterialParameters::*property) {
      return Field(&P::model, &M::materials, m.member, property);
    };
    keys->push_back(Key(prefix + "elastic_modulus", field(&MaterialParameters::elastic_modulus),
                        Dimension::kPressure, Above(0), what + " elastic modulus E; paper Table 2"));
    keys->push_back(Key(prefix + "poisson_ratio", field(&MaterialParameters::poisson_ratio),
                        Dimension::kDimensionless, Between(0, false, 0.5, true),
                        what + " Poisson's ratio; paper Table 2"));
    keys->push_back(Key(prefix + "thermal_conductivity", field(&MaterialParameters::thermal_conductivity),
                        Dimension::kThermalConductivity, Above(0), what + " thermal conductivity; paper Table 2"));
    keys->push_back(Key(prefix + "specific_heat", field(&MaterialParameters::specific_heat),
                        Dimension::kSpecificHeat, Above(0), what + " specific heat capacity; paper Table 2"));
    keys->push_back(Key(prefix + "density", field(&MaterialParameters::density), Dimension::kDensity, Above(0),
                        what + " density; not in the paper: " + m.handbook));
    keys->push_back(Key(prefix + "thermal_expansion", field(&MaterialParameters::thermal_expansion),
                        Dimension::kThermalExpansion, AtLeast(0),
                        what + " linear thermal expansion coefficient; not in the paper: " + m.handbook));
  }
}

// The usual spans (docs/MODEL.md §9, "Usual ranges"): where the contact, friction and support laws and their
// sources hold. A value beyond them is not refused (a study may probe a limit), but it is warned about, and a run
// that cannot finish names it.
void SetUsualSpans(std::vector<KeySpec>* keys) {
  auto span = [keys](const std::string& key, double low, double high, const std::string& why) {
    for (KeySpec& spec : *keys)
      if (spec.key == key) spec.usual_low = low, spec.usual_high = high, spec.usual_why = why;
  };
  span("contact.friction", 0, 1, "Coulomb coefficients of steel on steel, lubricated to dry: 0.05 to 0.8");
  span("tdb.drag.friction", 0, 0.05, "rolling-bearing friction coefficients: 0.001 to 0.005");
  const std::string kappa = "Hunt-Crossley kappa = 3(1 - e)/(2 v): restitution e above 0.3 at impacts from 0.2 m/s";
  for (const char* key : {"contact.kappa", "contact.radial.kappa", "contact.axial.kappa"}) span(key, 0, 5, kappa);
  const ModelParameters defaults;
  span("contact.radial.stiffness", defaults.contact.radial.stiffness * 1e-3, defaults.contact.radial.stiffness * 1e3,
       "three decades around the conformal line contact of docs/MODEL.md §9");
  span("contact.axial.stiffness", defaults.contact.axial.stiffness * 1e-3, defaults.contact.axial.stiffness * 1e3,
       "three decades around the end-face contact of docs/MODEL.md §9");
  const std::string mount = "from an elastomer mount (about 1e6 N/m) to a rigid steel housing (about 1e10 N/m)";
  for (const char* key : {"tdb.support.radial_stiffness", "tdb.support.axial_stiffness"}) span(key, 1e5, 1e11, mount);
  const std::string balls = "ball sets of bearings from 10 mm to 1 m bore: about 1e7 to 1e10 N/m";
  for (const char* key : {"tdb.balls.radial_stiffness", "tdb.balls.axial_stiffness"}) span(key, 1e6, 1e11, balls);
  const std::string damper = "up to squeeze-film dampers (about 1e5 to 1e6 N*s/m)";
  for (const char* key : {"tdb.support.radial_damping", "tdb.support.axial_damping", "tdb.balls.radial_damping",
                          "tdb.balls.axial_damping"})
    span(key, 0, 1e7, damper);
  span("contact.regularization_velocity", 1e-6, 0.1,
       "well below the slip speeds of a drop (m/s) and above what the tolerance can resolve");
  const std::string groove = "catalogue groove curvatures of ball bearings: 0.505 (deep, tight) to 0.57";
  for (const char* key : {"tdb.balls.inner_groove_curvature", "tdb.balls.outer_groove_curvature"})
    span(key, 0.505, 0.57, groove);
  const std::string gap = "radial gaps of magnetic-bearing machines: 0.1 to 5 mm";
  for (const char* key : {"gaps.magnetic_bearing_air_gap", "gaps.seal_clearance", "gaps.stator_clearance"})
    span(key, 0.1e-3, 5e-3, gap);
  // from the impact phase of a drop to the run-down of a flywheel on its backup bearings (up to 3 h unassisted:
  // Hawkins et al., ASME GT2007-28290); a run-down study's hour is no slip of the unit
  span("simulation.duration", 1e-3, 1e5, "from the impact phase (ms) to a run-down of hours (docs/MODEL.md §14)");
  span("thermal.lubricant_max_temperature", 323.15, 573.15,
       "grease and oil limits from 50 degC (mineral grease, long life) to 300 degC (PFPE)");
}

// The lower TDB of the rigid rotor (ModelParameters::lower_tdb): every tdb.* key again as tdb.lower.*, right after
// the tdb section (so that a study writes it as tdb: lower:), reading and writing lower_tdb through the tdb key's
// own accessor with the two bearings exchanged.
void AddLowerBearingKeys(std::vector<KeySpec>* keys) {
  std::vector<KeySpec> lower;
  std::size_t last_tdb = 0;
  for (std::size_t i = 0; i < keys->size(); ++i) {
    const KeySpec& spec = (*keys)[i];
    if (spec.key.rfind("tdb.", 0) != 0) continue;
    last_tdb = i;
    KeySpec clone = spec;
    clone.key = "tdb.lower." + spec.key.substr(4);
    clone.meaning = "rigid_rotor, the lower TDB: " + spec.meaning;
    for (std::string& related : clone.related)
      if (related.rfind("tdb.", 0) == 0) related = "tdb.lower." + related.substr(4);
    clone.get = [get = spec.get](const StudyParameters& p) {
      StudyParameters exchanged = p;
      std::swap(exchanged.model.tdb, exchanged.model.lower_tdb);
      return get(exchanged);
    };
    clone.set = [set = spec.set](StudyParameters& p, KeyValue value) {
      std::swap(p.model.tdb, p.model.lower_tdb);
      set(p, value);
      std::swap(p.model.tdb, p.model.lower_tdb);
    };
    lower.push_back(std::move(clone));
  }
  keys->insert(keys->begin() + static_cast<long>(last_tdb) + 1, lower.begin(), lower.end());
}

std::vector<KeySpec> BuildModelKeys() {
  using D = Dimension;
  using T = TdbParameters;
  using B = BallSetParameters;
  using S = SupportParameters;
  using G = DragParameters;
  using C = ContactParameters;
  using F = ContactSurfaceParameters;
  using O = SimulationOptions;
  std::vector<KeySpec> k;

  // rotor
  k.push_back(Key("rotor.mass", Field(&P::model, &M::rotor, &RotorParameters::mass), D::kMass, Above(0),
                  "rotor mass; paper Table 1"));
  k.push_back(Key("rotor.polar_inertia", Field(&P::model, &M::rotor, &RotorParameters::polar_inertia),
                  D::kInertia, Above(0), "rotor polar moment of inertia; paper Table 1"));
  k.push_back(Key("rotor.eccentricity", Field(&P::model, &M::rotor, &RotorParameters::eccentricity), D::kLength,
                  AtLeast(0), "mass-centre offset from the journal axis; paper Table 1 (G6.3)"));
  k.push_back(Key("rotor.drop_speed", Field(&P::model, &M::rotor, &RotorParameters::drop_speed),
                  D::kAngularSpeed, AtLeast(0),
                  "rotor spin when the magnetic bearings let go; paper §3 case 1 (3000 r/min)"));

  // the rigid rotor with tilt on two TDB planes (docs/MODEL.md §17)
  using R = RotorParameters;
  k.push_back(Choice("rotor.configuration", Field(&P::model, &M::rotor, &R::configuration),
                     {"single_plane", "rigid_rotor"},
                     "how the rotor moves: single_plane (the paper's model: one TDB, no tilt) or rigid_rotor (tilt "
                     "on the upper TDB, tdb.*, with axial and radial load, and the lower one, tdb.lower.*, radial "
                     "only)"));
  k.push_back(Key("rotor.transverse_inertia", Field(&P::model, &M::rotor, &R::transverse_inertia), D::kInertia,
                  Above(0),
                  "rigid_rotor: moment of inertia about a transverse axis through the mass centre; estimate for the "
                  "paper's rotor: a solid cylinder of its mass and polar inertia, 1.6 m long"));
  k.push_back(Key("rotor.upper_tdb_height", Field(&P::model, &M::rotor, &R::upper_tdb_height), D::kLength,
                  Anything(), "rigid_rotor: height of the upper TDB plane above the mass centre; estimate"));
  k.push_back(WithRelated(Key("rotor.lower_tdb_height", Field(&P::model, &M::rotor, &R::lower_tdb_height), D::kLength,
                              Anything(),
                              "rigid_rotor: height of the lower TDB plane above the mass centre (below it: "
                              "negative), below rotor.upper_tdb_height; estimate"),
                          {"rotor.upper_tdb_height"}));
  k.push_back(Key("rotor.couple_unbalance", Field(&P::model, &M::rotor, &R::couple_unbalance), D::kAngle,
                  Between(0, false, 0.1, true),
                  "rigid_rotor: tilt of the principal axis from the geometric axis (couple unbalance); its moment "
                  "(I_p - I_t) chi Omega^2 rotates with the rotor"));
  k.push_back(Key("rotor.couple_unbalance_phase", Field(&P::model, &M::rotor, &R::couple_unbalance_phase),
                  D::kAngle, Anything(), "rigid_rotor: angle of the couple unbalance ahead of the static one's"));
  k.push_back(Choice("rotor.release", Field(&P::model, &M::rotor, &R::release), {"at_rest", "orbit"},
                     "rigid_rotor: the state when the magnetic bearings let go: at_rest (centred, untilted) or orbit "
                     "(the forward synchronous orbit they held, of the radii below)"));
  k.push_back(WithRelated(Key("rotor.release_orbit_upper", Field(&P::model, &M::rotor, &R::release_orbit_upper),
                              D::kLength, AtLeast(0),
                              "rigid_rotor, release: orbit: the orbit's radius at the upper TDB plane, below "
                              "tdb.radial_clearance"),
                          {"tdb.radial_clearance"}));
  k.push_back(WithRelated(Key("rotor.release_orbit_lower", Field(&P::model, &M::rotor, &R::release_orbit_lower),
                              D::kLength, AtLeast(0),
                              "rigid_rotor, release: orbit: the orbit's radius at the lower TDB plane, below "
                              "tdb.lower.radial_clearance"),
                          {"tdb.lower.radial_clearance"}));
  k.push_back(Key("rotor.release_orbit_phase", Field(&P::model, &M::rotor, &R::release_orbit_phase), D::kAngle,
                  Anything(),
                  "rigid_rotor, release: orbit: the lower orbit's point ahead of the upper one's (0 cylindrical, "
                  "180 deg conical)"));

  // touchdown bearing geometry and rings
  k.push_back(Key("tdb.bore_diameter", Field(&P::model, &M::tdb, &T::bore_diameter), D::kLength, Above(0),
                  "inner-ring bore; paper Table 1"));
  k.push_back(WithRelated(Key("tdb.outer_diameter", Field(&P::model, &M::tdb, &T::outer_diameter), D::kLength,
                              Above(0), "outer-ring outer diameter, larger than the bore; paper Table 1"),
                          {"tdb.bore_diameter"}));
  k.push_back(Key("tdb.width", Field(&P::model, &M::tdb, &T::width), D::kLength, Above(0),
                  "bearing width; paper Table 1"));
  k.push_back(WithRelated(
      Key("tdb.pitch_diameter", Field(&P::model, &M::tdb, &T::pitch_diameter), D::kLength, Above(0),
          "ball pitch diameter d_m, between bore and outer diameter; 71938 pitch diameter, docs/MODEL.md §9"),
      {"tdb.bore_diameter", "tdb.outer_diameter"}));
  k.push_back(WithRelated(
      Key("tdb.end_face_outer_diameter", Field(&P::model, &M::tdb, &T::end_face_outer_diameter), D::kLength,
          Above(0),
          "outer diameter of the inner ring's end-face annulus (R_2), larger than the bore and at most the "
          "outer diameter; R_1..R_2 = 95..105 mm, docs/MODEL.md §9"),
      {"tdb.bore_diameter", "tdb.outer_diameter"}));
  k.push_back(WithRelated(Key("tdb.radial_clearance", Field(&P::model, &M::tdb, &T::radial_clearance),
                              D::kLength, Above(0),
                              "radial drop clearance h_b,r between journal and bore; paper Table 1"),
                          {"tdb.bore_diameter"}));
  k.push_back(Key("tdb.axial_clearance", Field(&P::model, &M::tdb, &T::axial_clearance), D::kLength, Above(0),
                  "axial drop clearance h_b,a (the rotor falls this far before it first touches the end face); "
                  "paper Table 1"));
  k.push_back(Key("tdb.inner_ring_mass", Field(&P::model, &M::tdb, &T::inner_ring_mass), D::kMass, Above(0),
                  "inner-ring mass; paper Table 1"));
  k.push_back(Key("tdb.outer_ring_mass", Field(&P::model, &M::tdb, &T::outer_ring_mass), D::kMass, Above(0),
                  "outer-ring mass; paper Table 1"));
  k.push_back(Derived("tdb.inner_ring_inertia", Field(&P::model, &M::tdb, &T::inner_ring_inertia), D::kInertia,
                      Above(0), "inner-ring polar moment of inertia J_b",
                      "thick ring m (R_1^2 + R_2^2)/2 between bore and end-face outer radius"));
  // the bearing set as a catalogue gives it; only the capacity checks use these (docs/MODEL.md §12)
  k.push_back(Key("tdb.bearing_count", Field(&P::model, &M::tdb, &T::bearing_count), D::kDimensionless,
                  Between(1, false, 2, false, "1 or 2"),
                  "ball bearings in the set; the paper's TDB is a pair of 71938AC (paper §2.1); the linearized "
                  "ball-set keys are the whole set's"));
  k.push_back(Choice("tdb.arrangement", Field(&P::model, &M::tdb, &T::arrangement),
                     {"face_to_face", "back_to_back", "tandem"},
                     "mounting of a pair: face_to_face (DF, X; the paper's), back_to_back (DB, O), tandem (DT)"));
  k.push_back(Key("tdb.axial_preload", Field(&P::model, &M::tdb, &T::axial_preload), D::kForce, AtLeast(0),
                  "axial preload of the set; default none: a touchdown bearing is usually mounted without"));

  // ball set between the rings (docs/MODEL.md §4)
  k.push_back(Key("tdb.balls.radial_stiffness", Field(&P::model, &M::tdb, &T::balls, &B::radial_stiffness),
                  D::kStiffness, Above(0), "ball-set radial stiffness K_b, linearized; docs/MODEL.md §9"));
  k.push_back(Key("tdb.balls.radial_damping", Field(&P::model, &M::tdb, &T::balls, &B::radial_damping),
                  D::kDamping, AtLeast(0), "ball-set radial damping C_b; docs/MODEL.md §9"));
  k.push_back(Key("tdb.balls.axial_stiffness", Field(&P::model, &M::tdb, &T::balls, &B::axial_stiffness),
                  D::kStiffness, Above(0), "ball-set axial stiffness, linearized; docs/MODEL.md §9"));
  k.push_back(Key("tdb.balls.axial_damping", Field(&P::model, &M::tdb, &T::balls, &B::axial_damping),
                  D::kDamping, AtLeast(0), "ball-set axial damping; docs/MODEL.md §9"));
  k.push_back(Key("tdb.balls.count", Field(&P::model, &M::tdb, &T::balls, &B::count), D::kDimensionless,
                  AtLeast(3),
                  "number of balls Z; estimate: a 71938AC (190x260x33) carries ~40-50 balls (docs/MODEL.md §4)"));
  k.push_back(WithRelated(
      Key("tdb.balls.diameter", Field(&P::model, &M::tdb, &T::balls, &B::diameter), D::kLength, Above(0),
          "ball diameter D_w, below the ring section; estimate: 11-13 mm balls for this section (docs/MODEL.md §4)"),
      {"tdb.outer_diameter", "tdb.bore_diameter"}));
  k.push_back(Key("tdb.balls.contact_angle", Field(&P::model, &M::tdb, &T::balls, &B::contact_angle), D::kAngle,
                  Between(0, true, kPi / 2, true, "in (0, pi/2) rad, i.e. (0, 90) deg"),
                  "contact angle alpha; the 'AC' suffix means 25 deg (paper §2.1)"));
  k.push_back(Derived("tdb.balls.static_load_rating",
                      Field(&P::model, &M::tdb, &T::balls, &B::static_load_rating), D::kForce, Above(0),
                      "basic static load rating C0 of one bearing (for the Palmgren load term)",
                      "ISO 76 estimate C0 = f0 Z D_w^2 cos(alpha) from the ball complement"));
  k.push_back(Derived("tdb.balls.hertz_constant", Field(&P::model, &M::tdb, &T::balls, &B::hertz_constant),
                      D::kHertzStiffness, Above(0),
                      "Hertzian load-deflection constant of the ball set for the thermally induced load (paper §2.3)",
                      "from the ball complement (Palmgren point contact, scaled to the hybrid pair's E*)"));
  k.push_back(Key("tdb.balls.inner_groove_curvature",
                  Field(&P::model, &M::tdb, &T::balls, &B::inner_groove_curvature), D::kDimensionless,
                  Between(0.5, true, 1, false),
                  "inner groove radius over ball diameter f_i; 0.52: the largest for which ISO 76's and ISO 281's "
                  "tables hold"));
  k.push_back(Key("tdb.balls.outer_groove_curvature",
                  Field(&P::model, &M::tdb, &T::balls, &B::outer_groove_curvature), D::kDimensionless,
                  Between(0.5, true, 1, false),
                  "outer groove radius over ball diameter f_o; 0.53: the largest for which ISO 76's and ISO 281's "
                  "tables hold"));
  k.push_back(Derived("tdb.balls.dynamic_load_rating",
                      Field(&P::model, &M::tdb, &T::balls, &B::dynamic_load_rating), D::kForce, Above(0),
                      "basic dynamic load rating C of one bearing (the damage indicator)",
                      "ISO 281 estimate C = b_m f_c (cos alpha)^0.7 Z^(2/3) D_w^1.8 from the ball complement"));

  // outer ring to housing (the paper's Figure 2: K_r, C_r, K_a, C_a)
  k.push_back(Key("tdb.support.radial_stiffness", Field(&P::model, &M::tdb, &T::support, &S::radial_stiffness),
                  D::kStiffness, Above(0),
                  "support radial stiffness K_r; docs/MODEL.md §9: series K_eff = 5.26e8 N/m puts sqrt(K_eff/m_r) at "
                  "4000 r/min"));
  k.push_back(Key("tdb.support.radial_damping", Field(&P::model, &M::tdb, &T::support, &S::radial_damping),
                  D::kDamping, AtLeast(0), "support radial damping C_r; docs/MODEL.md §9"));
  k.push_back(Key("tdb.support.axial_stiffness", Field(&P::model, &M::tdb, &T::support, &S::axial_stiffness),
                  D::kStiffness, Above(0), "support axial stiffness K_a; docs/MODEL.md §9"));
  k.push_back(Key("tdb.support.axial_damping", Field(&P::model, &M::tdb, &T::support, &S::axial_damping),
                  D::kDamping, AtLeast(0),
                  "support axial damping C_a; docs/MODEL.md §9: the axial bounce dies out after several impacts"));

  // bearing drag torque on the inner ring (docs/MODEL.md §4)
  k.push_back(Choice("tdb.drag.model", Field(&P::model, &M::tdb, &T::drag, &G::model),
                     {"palmgren", "constant_friction"},
                     "bearing drag torque law on the inner ring (docs/MODEL.md §4)"));
  k.push_back(Key("tdb.drag.friction", Field(&P::model, &M::tdb, &T::drag, &G::friction), D::kDimensionless,
                  AtLeast(0), "bearing internal COF mu_b of the constant_friction law; paper Table 1"));
  k.push_back(Key("tdb.drag.f0", Field(&P::model, &M::tdb, &T::drag, &G::f0), D::kDimensionless, AtLeast(0),
                  "Palmgren lubrication factor f0: 2 grease single row, 3.3 oil bath"));
  k.push_back(Key("tdb.drag.viscosity", Field(&P::model, &M::tdb, &T::drag, &G::viscosity),
                  D::kKinematicViscosity, AtLeast(0),
                  "lubricant kinematic viscosity nu; docs/MODEL.md §9 (grease-like)"));
  k.push_back(Key("tdb.drag.regularization_speed", Field(&P::model, &M::tdb, &T::drag, &G::regularization_speed),
                  D::kAngularSpeed, Above(0), "width of the smooth sign of the drag torque at zero speed"));

  // rotor-inner ring contacts
  k.push_back(Choice("contact.law", Field(&P::model, &M::contact, &C::law),
                     {"hunt_crossley", "lankarani_nikravesh", "flores", "linear"},
                     "normal contact force law (docs/MODEL.md §2); hunt_crossley is the paper's"));
  k.push_back(Key("contact.friction", Field(&P::model, &M::contact, &C::friction), D::kDimensionless, AtLeast(0),
                  "Coulomb friction coefficient mu between rotor and inner ring; paper Table 1"));
  k.push_back(Key("contact.kappa", Field(&P::model, &M::contact, &C::kappa), D::kSlowness, AtLeast(0),
                  "Hunt-Crossley damping factor kappa of both contacts; middle of the paper's 0.08-0.2 (docs/MODEL.md §9)"));
  k.push_back(Key("contact.restitution", Field(&P::model, &M::contact, &C::restitution), D::kDimensionless,
                  Between(0, true, 1, false), "coefficient of restitution e of lankarani_nikravesh and flores"));
  k.push_back(Choice("contact.slip_velocity", Field(&P::model, &M::contact, &C::slip_velocity),
                     {"contact_point", "paper_literal"},
                     "contact_point: both surface velocities at the contact point (docs/MODEL.md §3); paper_literal: "
                     "the paper's V_r, V_b"));
  k.push_back(Flag("contact.end_face_in_plane_friction",
                   Field(&P::model, &M::contact, &C::end_face_in_plane_friction),
                   "in-plane part of the end-face friction (paper §2.2 integrals)"));
  k.push_back(Key("contact.regularization_velocity", Field(&P::model, &M::contact, &C::regularization_velocity),
                  D::kVelocity, Above(0), "half-width of the C1 cubic smooth sign of Coulomb friction"));
  struct Surface {
    const char* name;
    ContactSurfaceParameters ContactParameters::*member;
    const char* what;
  };
  const Surface surfaces[] = {
      {"radial", &C::radial, "journal on bore; docs/MODEL.md §9: conformal line contact"},
      {"axial", &C::axial, "rotor shoulder on the end face; docs/MODEL.md §9: ~5 um approach under m_r g"},
  };
  for (const Surface& s : surfaces) {
    const std::string prefix = std::string("contact.") + s.name + ".";
    k.push_back(WithRelated(Key(prefix + "stiffness", Field(&P::model, &M::contact, s.member, &F::stiffness),
                                D::kContactStiffness, Above(0),
                                std::string("K of F = K delta^n, ") + s.what),
                            {prefix + "exponent"}));
    k.push_back(Key(prefix + "exponent", Field(&P::model, &M::contact, s.member, &F::exponent),
                    D::kDimensionless, Between(1, false, 3, false),
                    std::string("n of F = K delta^n, ") + s.what));
    k.push_back(Derived(prefix + "kappa", Field(&P::model, &M::contact, s.member, &F::kappa), D::kSlowness,
                        AtLeast(0), std::string("Hunt-Crossley kappa of the ") + s.name + " contact",
                        "contact.kappa"));
    k.push_back(Key(prefix + "damping", Field(&P::model, &M::contact, s.member, &F::damping), D::kDamping,
                    AtLeast(0), "viscous damping c of the linear law only"));
  }

  // materials: paper Table 2 plus handbook values
  AddMaterialKeys(&k);
  k.push_back(Key("materials.allowable_contact_stress", Field(&P::model, &M::materials,
                                                              &MaterialsParameters::allowable_contact_stress),
                  D::kPressure, Above(0),
                  "allowable contact stress for the verdict; ISO 76 reference for hardened bearing steel in line "
                  "contact (lower it for a soft journal)"));
  k.push_back(Key("materials.allowable_raceway_pressure",
                  Field(&P::model, &M::materials, &MaterialsParameters::allowable_raceway_pressure), D::kPressure,
                  Above(0),
                  "largest Hertz pressure of a ball on a raceway for the verdict; ISO 76 bases C0 of ball bearings "
                  "on 4200 MPa"));
  k.push_back(NotGiven("materials.max_end_face_pv",
                       Field(&P::model, &M::materials, &MaterialsParameters::max_end_face_pv), D::kPowerDensity,
                       Above(0), "largest end-face pressure x sliding speed (pV) while the shoulder rubs",
                       "not judged: no general value exists for a dry rub of hardened steel; take it from the "
                       "bearing maker or a rub test"));
  k.push_back(NotGiven("materials.max_end_face_power_density",
                       Field(&P::model, &M::materials, &MaterialsParameters::max_end_face_power_density),
                       D::kPowerDensity, Above(0), "largest friction power per end-face area (mu p v)",
                       "not judged: take it from the bearing maker or a rub test"));
  k.push_back(Key("materials.min_static_safety",
                  Field(&P::model, &M::materials, &MaterialsParameters::min_static_safety), D::kDimensionless,
                  Above(0),
                  "smallest static safety s0 = C0/P0 for the verdict; ISO 76 and catalogues: 1 for normal demands, "
                  "1.5-2 against shock loads"));

  // thermal network (docs/MODEL.md §5)
  k.push_back(Flag("thermal.enabled", Field(&P::model, &M::thermal, &ThermalParameters::enabled),
                   "thermal network on/off (docs/MODEL.md §5)"));
  k.push_back(Key("thermal.ambient_temperature", Field(&P::model, &M::thermal,
                                                       &ThermalParameters::ambient_temperature),
                  D::kTemperature, Above(0), "ambient and initial temperature; 20 degC"));
  k.push_back(Flag("thermal.expansion_load", Field(&P::model, &M::thermal, &ThermalParameters::expansion_load),
                   "feed the thermally induced load F_th into the drag (paper §2.3)"));
  using H = ThermalParameters;
  k.push_back(Derived("thermal.rubbing_heat_to_ring", Field(&P::model, &M::thermal, &H::rubbing_heat_to_ring),
                      D::kDimensionless, Between(0, false, 1, false),
                      "share of the rubbing heat that goes into the inner ring",
                      "by thermal effusivity sqrt(k rho c_p) of ring and rotor (Blok's partition)"));
  k.push_back(Derived("thermal.bearing_heat_to_balls", Field(&P::model, &M::thermal, &H::bearing_heat_to_balls),
                      D::kDimensionless, Between(0, false, 1, false),
                      "share of the bearing's drag heat that goes into the balls",
                      "by thermal effusivity of Si3N4 ball against GCr15 race (Blok's partition)"));
  k.push_back(Key("thermal.rotor_node_length", Field(&P::model, &M::thermal, &H::rotor_node_length), D::kLength,
                  Above(0), "axial length of the rotor's journal-region node; the bearing width"));
  k.push_back(Key("thermal.housing_mass", Field(&P::model, &M::thermal, &H::housing_mass), D::kMass, Above(0),
                  "bearing housing mass; not in the paper: estimate for a steel housing"));
  k.push_back(Key("thermal.housing_area", Field(&P::model, &M::thermal, &H::housing_area), D::kArea, Above(0),
                  "housing surface to air; not in the paper: estimate"));
  k.push_back(Key("thermal.housing_convection", Field(&P::model, &M::thermal, &H::housing_convection),
                  D::kHeatTransfer, AtLeast(0), "natural convection coefficient of the housing in still air "
                  "(handbook 5-25)"));
  k.push_back(Key("thermal.contact_conductance", Field(&P::model, &M::thermal, &H::contact_conductance),
                  D::kHeatTransfer, Above(0), "steel-on-steel contact conductance (handbook 1e3-1e5)"));
  k.push_back(Key("thermal.ball_contact_radius", Field(&P::model, &M::thermal, &H::ball_contact_radius),
                  D::kLength, Above(0), "radius of one ball/raceway contact patch; estimate at ~1 kN"));
  k.push_back(WithRelated(Key("thermal.runaway_temperature", Field(&P::model, &M::thermal,
                                                                   &H::runaway_temperature),
                              D::kTemperature, Above(0),
                              "temperature that reports thermal runaway, above the ambient; 150 degC: limit of "
                              "dimensional stability of GCr15"),
                          {"thermal.ambient_temperature"}));
  k.push_back(WithRelated(Key("thermal.lubricant_max_temperature",
                              Field(&P::model, &M::thermal, &H::lubricant_max_temperature), D::kTemperature,
                              Above(0),
                              "highest temperature of the lubricated rings and balls; 120 degC: lithium-soap grease "
                              "on mineral oil (makers give 110-130 degC; PFPE greases 200 degC and more)"),
                          {"thermal.ambient_temperature"}));
  struct Path {
    const char* name;
    std::optional<double> ThermalResistanceOverrides::*member;
    const char* what;
    bool convection;  // recomputed from the surface speed when not fixed
  };
  const Path paths[] = {
      {"rotor_ring", &ThermalResistanceOverrides::rotor_ring, "rotor journal to inner ring through the contact",
       false},
      {"ring_balls", &ThermalResistanceOverrides::ring_balls, "inner ring to balls (ball/raceway constriction)",
       false},
      {"balls_outer", &ThermalResistanceOverrides::balls_outer, "balls to outer ring", false},
      {"outer_housing", &ThermalResistanceOverrides::outer_housing, "outer ring to housing through the fit", false},
      {"housing_ambient", &ThermalResistanceOverrides::housing_ambient, "housing to ambient air (natural convection)",
       false},
      {"rotor_shaft", &ThermalResistanceOverrides::rotor_shaft,
       "journal region to the rest of the rotor (a 3000 kg sink at ambient)", false},
      {"rotor_ambient", &ThermalResistanceOverrides::rotor_ambient, "journal surface to air (rotating cylinder)",
       true},
      {"ring_ambient", &ThermalResistanceOverrides::ring_ambient, "inner-ring faces to air (rotating)", true},
  };
  for (const Path& path : paths) {
    k.push_back(Derived(std::string("thermal.resistance.") + path.name,
                        Field(&P::model, &M::thermal, &H::resistance, path.member), D::kThermalResistance,
                        Between(0, true, kInfinity, true, "> 0 (use a large value to cut a path)"),
                        std::string("thermal resistance of the path ") + path.what,
                        path.convection ? "by the thermal network from geometry and the surface speed (docs/MODEL.md §5)"
                                        : "by the thermal network from geometry and materials (docs/MODEL.md §5)"));
  }

  // radial gaps that must not close (docs/MODEL.md §13)
  using Gp = GapParameters;
  k.push_back(NotGiven("gaps.magnetic_bearing_air_gap", Field(&P::model, &M::gaps, &Gp::magnetic_bearing_air_gap),
                       D::kLength, Above(0),
                       "radial air gap of the magnetic bearings, from the housing axis (typically about twice the "
                       "touchdown clearance)",
                       "not given: the excursion against it is not judged"));
  k.push_back(NotGiven("gaps.seal_clearance", Field(&P::model, &M::gaps, &Gp::seal_clearance), D::kLength,
                       Above(0), "radial clearance of the tightest seal, from the housing axis",
                       "not given: the excursion against it is not judged"));
  k.push_back(NotGiven("gaps.stator_clearance", Field(&P::model, &M::gaps, &Gp::stator_clearance), D::kLength,
                       Above(0), "radial clearance of any other stator (motor air gap, sensor), from the housing axis",
                       "not given: the excursion against it is not judged"));
  // the run-down after the drop, drive tripped (docs/MODEL.md §14): what brakes the rotor besides the TDB. Defaults
  // none: the rotor runs down on the TDB alone, all its energy goes through the bearing (the conservative case)
  using Bk = BrakingParameters;
  k.push_back(Key("braking.constant_torque", Field(&P::model, &M::braking, &Bk::constant_torque), D::kTorque,
                  AtLeast(0),
                  "speed-independent braking torque M_c on the rotor: seals, the drive's own bearings, hysteresis "
                  "in the motor iron, a mechanical brake; default 0: the TDB alone brakes the rotor, the conservative case"));
  k.push_back(Key("braking.viscous_coefficient", Field(&P::model, &M::braking, &Bk::viscous_coefficient),
                  D::kRotaryDamping, AtLeast(0),
                  "c_v of the braking torque c_v |omega|: eddy currents in the iron of an open-circuit permanent-magnet "
                  "motor or bearing; default 0 (conservative)"));
  k.push_back(Key("braking.windage_coefficient", Field(&P::model, &M::braking, &Bk::windage_coefficient),
                  D::kWindage, AtLeast(0),
                  "c_w of the braking torque c_w omega^2: turbulent gas friction of the rotor (docs/MODEL.md §14 "
                  "estimates it for the paper's rotor in air); default 0: in vacuum, or the conservative case"));
  k.push_back(Key("environment.gravity", Field(&P::model, &M::environment, &EnvironmentParameters::gravity),
                  D::kAcceleration, AtLeast(0), "gravitational acceleration, along -z"));

  // integration and summary
  k.push_back(Key("simulation.duration", Field(&P::options, &O::duration), D::kTime, Above(0),
                  "simulated time after the magnetic bearings let go"));
  k.push_back(WithRelated(Key("simulation.output_interval", Field(&P::options, &O::output_interval), D::kTime,
                              Above(0), "time step of the time series (dense output), at most the duration"),
                          {"simulation.duration"}));
  k.push_back(Key("simulation.relative_tolerance", Field(&P::options, &O::relative_tolerance),
                  D::kDimensionless, Between(0, true, 1e-2, false),
                  "CVODES relative tolerance; absolute tolerances scale from it"));
  k.push_back(Key("simulation.settle_fraction", Field(&P::options, &O::settle_fraction), D::kDimensionless,
                  Between(0, true, 1, false), "last part of the run over which the settled metrics are taken"));
  k.push_back(Key("simulation.max_steps", Field(&P::options, &O::max_steps), D::kDimensionless, AtLeast(1),
                  "integrator step budget for the whole run"));
  k.push_back(Derived("simulation.max_energy_residual", Field(&P::options, &O::max_energy_residual),
                      D::kDimensionless, Between(0, true, 1, false),
                      "the run stops when the energy audit's residual passes it (docs/MODEL.md §6)",
                      "max(1e-4, 0.1 relative_tolerance)"));
  // the whole drop (docs/MODEL.md §14): when it ends, what happens at runaway, how it is integrated
  k.push_back(WithRelated(Choice("simulation.until", Field(&P::options, &O::until), {"duration", "standstill", "speed"},
                                 "what ends the drop besides the time limit simulation.duration and thermal runaway: "
                                 "duration (only the limit; the default, as before), standstill "
                                 "(simulation.standstill_speed), speed (simulation.end_speed)"),
                          {"simulation.end_speed"}));
  k.push_back(Key("simulation.standstill_speed", Field(&P::options, &O::standstill_speed), D::kAngularSpeed,
                  Above(0),
                  "until: standstill ends the drop when the rotor spin falls to this; 10 r/min: the rotor turns once "
                  "in 6 s, the bearing no longer heats"));
  k.push_back(WithRelated(NotGiven("simulation.end_speed", Field(&P::options, &O::end_speed), D::kAngularSpeed,
                                   Above(0),
                                   "until: speed ends the drop when the rotor spin falls to this (e.g. where the "
                                   "magnetic bearings may catch the rotor again)",
                                   "required with until: speed, unused otherwise"),
                          {"simulation.until"}));
  k.push_back(Choice("simulation.at_runaway", Field(&P::options, &O::at_runaway), {"seize", "continue"},
                     "when a ring or the balls reach thermal.runaway_temperature: seize ends the drop there (the "
                     "bearing is taken as seized; end state thermal_runaway), continue goes on with every value past "
                     "the first temperature limit marked outside the model's validity"));
  k.push_back(Choice("simulation.integration", Field(&P::options, &O::integration), {"auto", "full", "multiscale"},
                     "auto: full for a drop of at most 2 s, multiscale beyond; full: every whirl period resolved; "
                     "multiscale: the slow states (speeds, temperatures) sped up over a steady whirl "
                     "(docs/MODEL.md §14.3)"));
  k.push_back(Key("simulation.multiscale_tolerance", Field(&P::options, &O::multiscale_tolerance),
                  D::kDimensionless, Between(0, true, 0.1, false),
                  "multiscale: the largest relative change of the rotor speed and of the thermally induced load over one "
                  "averaging window; 1 %: keeps the validation drops of docs/MODEL.md §14.3 within 2 % of full"));
  k.push_back(Key("simulation.max_speedup", Field(&P::options, &O::max_speedup), D::kDimensionless, AtLeast(1),
                  "multiscale: the largest factor by which the slow states are sped up over the whirl"));
  k.push_back(Key("simulation.full_resolution_time", Field(&P::options, &O::full_resolution_time), D::kTime,
                  Above(0),
                  "the impact phase written at output_interval; after it, outside the windows around transitions, "
                  "the time series is written as envelopes (value, min, max) over envelope_interval"));
  k.push_back(WithRelated(Derived("simulation.envelope_interval", Field(&P::options, &O::envelope_interval), D::kTime,
                                  Above(0),
                                  "width of one envelope row of a long drop's time series, at least output_interval",
                                  "duration / 5000 (a 400 s drop: 0.08 s rows)"),
                          {"simulation.output_interval", "simulation.duration"}));
  SetUsualSpans(&k);
  AddLowerBearingKeys(&k);
  return k;
}

}  // namespace

std::string UnusualValue::Describe() const {
  const std::string unit = spec->SiUnit().empty() ? "-" : std::string(spec->SiUnit());
  return fmt::format("{} = {:.4g} {} is outside its usual {:.3g} to {:.3g} {} ({})", spec->key, value, unit,
                     spec->usual_low, spec->usual_high, unit, spec->usual_why);
}

std::vector<UnusualValue> UnusualValues(const StudyParameters& parameters) {
  std::vector<UnusualValue> unusual;
  for (const KeySpec& spec : ModelKeys()) {
    if (spec.kind != ValueKind::kNumber && spec.kind != ValueKind::kDerivedNumber &&
        spec.kind != ValueKind::kOptionalNumber)
      continue;
    if (!std::isfinite(spec.usual_low)) continue;
    const KeyValue value = spec.get(parameters);
    if (!value) continue;
    const double number = *value;
    if (number < spec.usual_low || number > spec.usual_high) unusual.push_back({&spec, number});
  }
  return unusual;
}

bool Range::Contains(double value) const {
  if (low_open ? !(value > low) : !(value >= low)) return false;
  if (high_open ? !(value < high) : !(value <= high)) return false;
  return true;
}

std::string Range::Describe(std::string_view unit) const {
  if (!text.empty()) return text;
  const bool has_low = std::isfinite(low);
  const bool has_high = std::isfinite(high);
  // the unit only where a bound is not zero ("> 0" reads the same in every unit)
  auto with_unit = [&](double bound) {
    std::string s = FormatNumber(bound);
    if (bound != 0.0 && !unit.empty()) s += " " + std::string(unit);
    return s;
  };
  if (has_low && has_high) {
    std::string s = fmt::format("in {}{}, {}{}", low_open ? "(" : "[", FormatNumber(low), FormatNumber(high),
                                high_open ? ")" : "]");
    if (!unit.empty()) s += " " + std::string(unit);
    return s;
  }
  if (has_low) return fmt::format("{} {}", low_open ? ">" : ">=", with_unit(low));
  if (has_high) return fmt::format("{} {}", high_open ? "<" : "<=", with_unit(high));
  return "any number";
}

const std::vector<KeySpec>& ModelKeys() {
  static const std::vector<KeySpec> keys = BuildModelKeys();
  return keys;
}

std::string ReadableKeyValue(std::string_view key, double si) {
  if (!std::isfinite(si)) return "n/a";
  const KeySpec* spec = FindKey(key);
  const std::string engineering = spec ? InEngineeringUnit(spec->dimension, si) : std::string();
  if (!engineering.empty()) return engineering;
  const std::string unit = spec ? std::string(spec->SiUnit()) : std::string();
  return unit.empty() || unit == "-" ? fmt::format("{:.4g}", si) : fmt::format("{:.4g} {}", si, unit);
}

const KeySpec* FindKey(std::string_view key) {
  for (const KeySpec& spec : ModelKeys())
    if (spec.key == key) return &spec;
  return nullptr;
}

bool RigidRotorOnlyKey(std::string_view key) {
  if (key.rfind("tdb.lower.", 0) == 0) return true;
  for (std::string_view rotor : {"rotor.transverse_inertia", "rotor.upper_tdb_height", "rotor.lower_tdb_height",
                                 "rotor.couple_unbalance", "rotor.couple_unbalance_phase", "rotor.release",
                                 "rotor.release_orbit_upper", "rotor.release_orbit_lower", "rotor.release_orbit_phase"})
    if (key == rotor) return true;
  return false;
}

std::string FormatNumber(double value) { return fmt::format("{}", value); }

std::string FormatValue(const KeySpec& spec, const KeyValue& value) {
  if (!value) return spec.kind == ValueKind::kOptionalNumber ? "none" : "derived";
  switch (spec.kind) {
    case ValueKind::kBool:
      return *value != 0.0 ? "true" : "false";
    case ValueKind::kEnum: {
      const auto index = static_cast<std::size_t>(*value);
      if (index >= spec.enum_names.size()) throw std::logic_error(spec.key + ": enum index out of range");
      return spec.enum_names[index];
    }
    case ValueKind::kInteger:
      return fmt::format("{}", static_cast<long long>(*value));
    case ValueKind::kNumber:
    case ValueKind::kDerivedNumber:
    case ValueKind::kOptionalNumber:
      return FormatNumber(*value);
  }
  return FormatNumber(*value);
}

const std::vector<TableKeySpec>& TableKeys() {
  static const std::vector<TableKeySpec> keys = [] {
    TableKeySpec torque;
    torque.key = "braking.torque_table";
    torque.x = {"speed", Dimension::kAngularSpeed, AtLeast(0)};
    torque.y = {"torque", Dimension::kTorque, AtLeast(0)};
    torque.meaning =
        "process load on the rotor against its speed, [[speed, torque], ...] with speeds strictly ascending: "
        "linear between the rows, the end values held beyond them, added to the other braking terms (e.g. a "
        "compressor's aerodynamic load)";
    torque.empty_means = "no process load";
    torque.get = [](const StudyParameters& p) { return p.model.braking.torque_table; };
    torque.set = [](StudyParameters& p, TableRows rows) { p.model.braking.torque_table = std::move(rows); };
    return std::vector<TableKeySpec>{torque};
  }();
  return keys;
}

const TableKeySpec* FindTableKey(std::string_view key) {
  for (const TableKeySpec& spec : TableKeys())
    if (spec.key == key) return &spec;
  return nullptr;
}

std::optional<TableRowProblem> FindTableProblem(const TableKeySpec& spec, const TableRows& rows) {
  // SI as the rules are stated, and the engineering reading where there is one: "104.71975511965977 rad/s (1000 rpm)"
  auto with_unit = [](const TableColumn& column, double value) {
    const std::string_view unit = SiUnitName(column.dimension);
    const std::string engineering = InEngineeringUnit(column.dimension, value);
    return FormatNumber(value) + (unit.empty() ? "" : " " + std::string(unit)) +
           (engineering.empty() ? "" : " (" + engineering + ")");
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& [x, y] = rows[i];
    if (!spec.x.range.Contains(x))
      return TableRowProblem{i, true,
                             fmt::format("{} must be {}, got {}", spec.x.name,
                                         spec.x.range.Describe(SiUnitName(spec.x.dimension)), with_unit(spec.x, x))};
    if (!spec.y.range.Contains(y))
      return TableRowProblem{i, false,
                             fmt::format("{} must be {}, got {}", spec.y.name,
                                         spec.y.range.Describe(SiUnitName(spec.y.dimension)), with_unit(spec.y, y))};
    if (spec.x_ascending && i > 0 && !(x > rows[i - 1].first))
      return TableRowProblem{i, true,
                             fmt::format("{}s must be strictly ascending: {} after {} in the row before",
                                         spec.x.name, with_unit(spec.x, x), with_unit(spec.x, rows[i - 1].first))};
  }
  return std::nullopt;
}

std::string FormatTable(const TableKeySpec& spec, const TableRows& rows, bool readable) {
  // readable: every value with its unit, the engineering one where it reads back exactly
  auto text = [readable](const TableColumn& column, double value) {
    if (!readable) return FormatNumber(value);
    std::string written = ExactStudyText(column.dimension, value);
    const std::string_view unit = SiUnitName(column.dimension);
    if (written.find(' ') == std::string::npos && !unit.empty()) written += " " + std::string(unit);
    return written;
  };
  std::string out;
  for (const auto& [x, y] : rows)
    out += fmt::format("{}[{}, {}]", out.empty() ? "" : ", ", text(spec.x, x), text(spec.y, y));
  return "[" + out + "]";
}

bool SameParameters(const StudyParameters& a, const StudyParameters& b) {
  // two single-plane models are the same when the keys that model reads agree (the lower TDB's do not count)
  const bool single_plane = a.model.rotor.configuration == RotorConfiguration::kSinglePlane &&
                            b.model.rotor.configuration == RotorConfiguration::kSinglePlane;
  for (const KeySpec& spec : ModelKeys())
    if (!(single_plane && RigidRotorOnlyKey(spec.key)) && spec.get(a) != spec.get(b)) return false;
  for (const TableKeySpec& spec : TableKeys())
    if (spec.get(a) != spec.get(b)) return false;
  return true;
}

}  // namespace tdb::study
