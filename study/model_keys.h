// The key registry of study files: one entry per model key (every field of ModelParameters and
// SimulationOptions), with its kind, default, SI unit, allowed range, meaning, and accessors into the structs.
//
// Defaults are read from default-constructed structs, never written here a second time, so core/parameters.h
// stays the one place a default lives. The dotted names are the contract users write (the README, `tdb init`).
#ifndef TDB_STUDY_MODEL_KEYS_H_
#define TDB_STUDY_MODEL_KEYS_H_

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "study/units.h"
#include "core/parameters.h"

namespace tdb::study {

// Everything a study file sets that the core consumes.
struct StudyParameters {
  ModelParameters model;
  SimulationOptions options;
};

enum class ValueKind {
  kNumber,         // double
  kInteger,        // int or long
  kBool,           // true / false
  kEnum,           // one of `enum_names`
  kDerivedNumber,  // std::optional<double>: empty means "derived from other keys" (ResolveDerivedDefaults)
  kOptionalNumber,  // std::optional<double>: empty means "not given" (written `none`): its check is not judged
};

// The allowed values of a number: an interval with open or closed ends (infinite ends are open).
struct Range {
  double low = -std::numeric_limits<double>::infinity();
  bool low_open = true;
  double high = std::numeric_limits<double>::infinity();
  bool high_open = true;
  // how to say the rule when numbers would read badly (e.g. "in (0, pi/2) rad"); empty: from the bounds
  std::string text;

  bool Contains(double value) const;
  // "> 0", ">= 0", "in (0, 1]", "<= 1e-2" with the SI unit where it helps
  std::string Describe(std::string_view unit) const;
};

// A key's value in SI as one type for all kinds: numbers as is, integers exactly, bools 0/1, enums as the
// index into enum_names, an empty optional for "derived".
using KeyValue = std::optional<double>;

struct KeySpec {
  std::string key;  // dotted path, e.g. "tdb.radial_clearance"
  ValueKind kind = ValueKind::kNumber;
  Dimension dimension = Dimension::kDimensionless;
  Range range;
  std::vector<std::string> enum_names;  // in the order of the C++ enumerators
  std::string meaning;                  // one line: what it is and where its default comes from
  std::string derived;  // kDerivedNumber: how the default is derived; kOptionalNumber: what `none` means
  // keys a cross-field rule of this key involves: where to point when this key kept its default
  std::vector<std::string> related;
  // [SI] the span the model and its sources cover (NaN: none stated); a value outside it is valid, but a run
  // may fail or mislead (the warning of UnusualValues)
  double usual_low = std::numeric_limits<double>::quiet_NaN();
  double usual_high = std::numeric_limits<double>::quiet_NaN();
  std::string usual_why;  // where the span comes from
  std::function<KeyValue(const StudyParameters&)> get;
  std::function<void(StudyParameters&, KeyValue)> set;

  KeyValue Default() const { return get(StudyParameters{}); }
  std::string_view SiUnit() const { return SiUnitName(dimension); }
};

// Every model key, grouped by section in the order they are written to a study (groups are contiguous).
const std::vector<KeySpec>& ModelKeys();

// The entry for a dotted key, or nullptr.
const KeySpec* FindKey(std::string_view key);

// Whether a key is read by the rigid rotor only (rotor.configuration = rigid_rotor): the lower TDB's tdb.lower.*
// and the rotor's geometry (transverse inertia, plane heights, couple unbalance) and release. A single-plane
// study's written forms leave them out.
bool RigidRotorOnlyKey(std::string_view key);

// A value of `key` as a person reads it: in its engineering unit ("0.15 mm", "3000 rpm"), else with its SI unit
// to 4 significant digits ("6.4e+07 N/m"); "n/a" when not finite.
std::string ReadableKeyValue(std::string_view key, double si);

// The value as a study file writes it: shortest round-trip number ("0.0003", "5000000000"), integer, true/false,
// enum name, "derived" for an empty optional.
std::string FormatValue(const KeySpec& spec, const KeyValue& value);

// A number written with the shortest representation that reads back to the same double.
std::string FormatNumber(double value);

// A numeric value of `parameters` outside its key's usual span (KeySpec::usual_low..usual_high).
struct UnusualValue {
  const KeySpec* spec = nullptr;
  double value = 0;  // [SI]
  // "contact.friction = 1e+23 - is outside its usual 0 to 1 - (Coulomb coefficients of steel on steel, ...)"
  std::string Describe() const;
};
// Every such value, in the order of ModelKeys(). What a study is warned about, and what a run that cannot finish
// names as its likely cause.
std::vector<UnusualValue> UnusualValues(const StudyParameters& parameters);

// ---- table keys

// A model key whose value is a table of (x, y) rows rather than one number: braking.torque_table, the process load
// against the rotor speed. It cannot be a KeyValue, so it has a registry of its own beside ModelKeys(), read by the
// study loader, written by the effective study and `tdb init`, listed by `tdb keys` and compared by SameParameters.
using TableRows = std::vector<std::pair<double, double>>;  // [SI] rows in the order written

struct TableColumn {
  std::string name;  // "speed", "torque": what messages call it
  Dimension dimension = Dimension::kDimensionless;
  Range range;
};

struct TableKeySpec {
  std::string key;  // dotted, e.g. "braking.torque_table"; its section has number keys too (it is written after them)
  TableColumn x, y;
  bool x_ascending = true;  // the x column strictly ascending (a function of x, interpolated)
  std::string meaning;      // one line, with where its default comes from
  std::string empty_means;  // what the default, an empty table (written []), means
  std::function<TableRows(const StudyParameters&)> get;
  std::function<void(StudyParameters&, TableRows)> set;

  TableRows Default() const { return get(StudyParameters{}); }
};

const std::vector<TableKeySpec>& TableKeys();
const TableKeySpec* FindTableKey(std::string_view key);

// The first row that breaks the key's rules, as (row index, what is wrong), or nothing: a value outside its
// column's range, an x not above the previous one. What the loader reports at the row, and tests pin.
struct TableRowProblem {
  std::size_t row = 0;
  bool in_x = true;     // the x value is wrong (else the y value)
  std::string message;  // "torque must be >= 0, got -5 N*m", "speeds must be strictly ascending: 0 rad/s after ..."
};
std::optional<TableRowProblem> FindTableProblem(const TableKeySpec& spec, const TableRows& rows);

// The table as a study file writes it: "[[0, 0], [314.1592653589793, 120]]" in SI (the effective study), or with
// `readable` in engineering units where they read back exactly ("[[0 rpm, 0 N*m], [3000 rpm, 120 N*m]]"); "[]"
// when empty.
std::string FormatTable(const TableKeySpec& spec, const TableRows& rows, bool readable = false);

// Whether two parameter sets agree on every registered key, table keys included (the structs have no operator==);
// of two single-plane sets, the rigid rotor's keys (RigidRotorOnlyKey) are not compared.
bool SameParameters(const StudyParameters& a, const StudyParameters& b);

}  // namespace tdb::study

#endif  // TDB_STUDY_MODEL_KEYS_H_
