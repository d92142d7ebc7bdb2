#include "cli/study_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/calibrate_section.h"
#include "cli/embedded_study.h"
#include "cli/optimize_study.h"
#include "cli/text_input.h"
#include "cli/yaml_reader.h"
#include "study/units.h"

namespace tdb::cli {
namespace {

// ---- what a study may contain besides the model keys

const char* const kStudyKeys[] = {"study.name", "study.kind", "study.description"};

// the top-level sections in the order a study lists them (for messages)
const char* const kTopLevelSections[] = {"study", "rotor",       "tdb",        "contact", "materials", "thermal",  "gaps",
                                         "braking", "environment", "simulation", "sweep", "optimize", "calibrate"};

// the sections of the kinds, read as YAML trees (the model sections are read key by key)
const std::vector<std::string> kSweepKeys = {"parameters", "limit_speed_tolerance", "spectrum_max_frequency"};

bool IsKindSection(std::string_view top) { return top == "sweep" || top == "optimize" || top == "calibrate"; }

bool IsStudyKey(std::string_view key) {
  return std::find(std::begin(kStudyKeys), std::end(kStudyKeys), key) != std::end(kStudyKeys);
}

bool IsLeaf(std::string_view key) { return FindKey(key) != nullptr || FindTableKey(key) != nullptr || IsStudyKey(key); }

// every proper dotted prefix of a known key ("tdb", "tdb.balls", "materials.rotor", "study")
const std::vector<std::string>& Groups() {
  static const std::vector<std::string> groups = [] {
    std::vector<std::string> all;
    auto add_prefixes = [&](const std::string& key) {
      for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
        std::string prefix = key.substr(0, dot);
        if (std::find(all.begin(), all.end(), prefix) == all.end()) all.push_back(prefix);
      }
    };
    for (const char* key : kStudyKeys) add_prefixes(key);
    for (const KeySpec& spec : ModelKeys()) add_prefixes(spec.key);
    for (const TableKeySpec& spec : TableKeys()) add_prefixes(spec.key);
    return all;
  }();
  return groups;
}

bool IsGroup(std::string_view key) {
  const auto& groups = Groups();
  return std::find(groups.begin(), groups.end(), key) != groups.end();
}

// the direct children of a section, e.g. "bore_diameter, ..., balls.*, support.*" for "tdb"
std::string ChildrenOf(std::string_view section) {
  std::vector<std::string> children;
  auto add = [&](std::string_view key) {
    if (key.size() <= section.size() + 1 || key.substr(0, section.size()) != section || key[section.size()] != '.')
      return;
    std::string_view rest = key.substr(section.size() + 1);
    const std::size_t dot = rest.find('.');
    std::string child = dot == std::string_view::npos ? std::string(rest) : std::string(rest.substr(0, dot)) + ".*";
    if (std::find(children.begin(), children.end(), child) == children.end()) children.push_back(child);
  };
  for (const char* key : kStudyKeys) add(key);
  for (const KeySpec& spec : ModelKeys()) add(spec.key);
  for (const TableKeySpec& spec : TableKeys()) add(spec.key);
  return Join(children);
}

// an unknown key of the model sections: a suggestion from the key registry, or what the nearest section has
std::string UnknownModelKeyMessage(const std::string& key) {
  const std::string suggestion = SuggestKey(key);
  if (!suggestion.empty()) return fmt::format("unknown key; did you mean '{}'?", suggestion);
  // the nearest known section above the key lists what may go there
  std::string_view section = Parent(key);
  while (!section.empty() && !IsGroup(section)) section = Parent(section);
  if (section.empty()) {
    std::vector<std::string> sections(std::begin(kTopLevelSections), std::end(kTopLevelSections));
    return fmt::format("unknown section; a study has: {}", Join(sections));
  }
  return fmt::format("unknown key; the keys of '{}' are: {} (`tdb init` writes every key with its meaning)",
                     section, ChildrenOf(section));
}

// ---- the entries of a study: one per model or study key set in the file or by --set

struct Entry : KeyReading {
  Location key_location;
  bool is_section = false;  // a known section given something other than a map
  // a table key (braking.torque_table): its value as written, and the rows read from it in SI
  const TableKeySpec* table = nullptr;
  YamlNode node;
  TableRows rows;
};

Entry MakeEntry(const YamlNode& node) {
  Entry entry;
  entry.key = node.key;
  entry.key_location = node.key_where;
  entry.where = node.where;
  entry.type = node.type;
  entry.text = node.text;
  entry.table = FindTableKey(node.key);
  if (entry.table) entry.node = node;
  return entry;
}

// All that the passes collect from the file and the overrides.
struct Collected {
  std::vector<Entry> entries;  // file entries in document order, then --set entries in command-line order
  std::map<std::string, Location> sections;  // where each model section of the file starts
  // the sweep section as one map: the entries of `sweep: {...}` and the dotted keys (`sweep.parameters: ...`)
  // in document order; its key_where is where the first of them is written
  std::optional<YamlNode> sweep;
  std::optional<YamlNode> optimize;   // the optimize section (cli/optimize_study.cc reads it)
  std::optional<YamlNode> calibrate;  // the calibrate section (cli/calibrate_section.cc reads it)
};

YamlNode EmptySweepSection(const Location& where) {
  YamlNode sweep;
  sweep.type = YamlNode::Type::kMap;
  sweep.name = sweep.key = "sweep";
  sweep.where = sweep.key_where = where;
  return sweep;
}

// the sweep section, nested ("sweep: {parameters: ...}") or dotted ("sweep.parameters: ...")
void CollectSweep(const YamlNode& node, Collected* out) {
  if (!out->sweep) out->sweep = EmptySweepSection(node.key_where);
  if (node.key != "sweep") {
    YamlNode item = node;
    item.name = node.key.substr(std::string("sweep.").size());
    out->sweep->children.push_back(std::move(item));
    return;
  }
  if (node.IsNull()) return;
  if (!node.IsMap())
    node.Fail(fmt::format("is a section: expected its keys beneath it ({}), got {}", Join(kSweepKeys), Describe(node)));
  for (const YamlNode& item : node.children) out->sweep->children.push_back(item);
}

void Flatten(const YamlNode& map, Collected* out) {
  for (const YamlNode& node : map.children) {
    const std::string& key = node.key;
    if (key == "sweep" || key.rfind("sweep.", 0) == 0) {
      CollectSweep(node, out);
      continue;
    }
    if (key == "optimize" || key.rfind("optimize.", 0) == 0) {
      if (key != "optimize") Fail(node.key_where, key, "write the optimize section nested (optimize: {...})");
      out->optimize = node;
      continue;
    }
    if (key == "calibrate" || key.rfind("calibrate.", 0) == 0) {
      if (key != "calibrate") Fail(node.key_where, key, "write the calibrate section nested (calibrate: {...})");
      out->calibrate = node;
      continue;
    }
    if (IsLeaf(key)) {
      out->entries.push_back(MakeEntry(node));
      continue;
    }
    if (IsGroup(key)) {
      out->sections.emplace(key, node.key_where);
      if (node.IsMap()) {
        Flatten(node, out);
      } else if (!node.IsNull()) {  // an empty section is fine
        Entry entry = MakeEntry(node);
        entry.is_section = true;
        out->entries.push_back(std::move(entry));
      }
      continue;
    }
    Fail(node.key_where, key, UnknownModelKeyMessage(key));
  }
}

// ---- --set

// One --set KEY=VALUE: a model or study key (an entry, as if the file ended with it), or a key of the sweep,
// optimize or calibrate section (applied to that section's tree).
struct Override {
  Entry entry;
  bool in_section = false;
  std::vector<KeyStep> steps;  // in_section: the key, its section first
  YamlNode value;              // in_section
};

// the value is YAML (so `0.3 mm`, `true`, `palmgren`, `"0.3 mm"`, `[1, 2]` all work)
Override ParseOverride(const std::string& text, const std::string& source) {
  const std::size_t equals = text.find('=');
  const std::string key = Trim(text.substr(0, std::min(equals, text.size())));
  if (equals == std::string::npos || key.empty())
    throw InputError(fmt::format("--set {}: expected KEY=VALUE, e.g. --set tdb.radial_clearance=\"0.3 mm\"", text));
  const std::string value_text = text.substr(equals + 1);
  if (const std::size_t bad = FindInvalidUtf8(text); bad != std::string::npos) {
    const auto byte = static_cast<unsigned char>(text[bad]);
    if (bad > equals)  // in the value: the key is readable
      throw InputError(fmt::format("--set {}=...: {}: not UTF-8: byte 0x{:02X} (byte {} of the value)", key, key,
                                   byte, bad - equals));
    throw InputError(fmt::format("--set: not UTF-8: byte 0x{:02X} (byte {} of KEY=VALUE)", byte, bad + 1));
  }
  const Location location = SetLocation(source, text);
  Override result;
  Entry& entry = result.entry;
  entry.key = key;
  entry.key_location = location;
  entry.where = location;
  if (key == "study.name" || key == "study.description") {
    // free text: taken as written, not as YAML
    entry.type = YamlNode::Type::kScalar;
    entry.text = value_text;
    return result;
  }
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& error) {
    Fail(location, key, fmt::format("cannot read the value: {}", error.msg));
  }
  if (IsKindSection(key.substr(0, key.find_first_of(".[")))) {
    result.in_section = true;
    result.steps = SplitKey(key, location);
    result.value = ReadSetValue(value, JoinKey("", result.steps), location);
    return result;
  }
  const YamlNode node = ReadSetValue(value, key, location);
  entry.type = node.type;
  entry.text = node.text;
  entry.table = FindTableKey(key);
  if (entry.table) entry.node = node;
  return result;
}

void CheckOverrideKey(const Entry& entry) {
  if (IsLeaf(entry.key)) return;
  if (IsGroup(entry.key)) {
    const std::string children = ChildrenOf(entry.key);
    Fail(entry.key_location, entry.key,
         fmt::format("is a section, not a key; set one of its keys: {}", children));
  }
  Fail(entry.key_location, entry.key, UnknownModelKeyMessage(entry.key));
}

// A --set of a key of the sweep, optimize or calibrate section: the value replaces what the file has there (a
// section the file does not have starts empty).
void ApplySectionOverride(const Override& set, Collected* collected) {
  const Location& where = set.entry.key_location;
  const std::string& top = set.steps.front().name;
  std::optional<YamlNode>& section = top == "sweep" ? collected->sweep : top == "optimize" ? collected->optimize
                                                                                          : collected->calibrate;
  if (set.steps.size() == 1) {
    const std::vector<std::string>& keys = top == "sweep"      ? kSweepKeys
                                           : top == "optimize" ? OptimizeSectionKeys()
                                                               : CalibrateSectionKeys();
    Fail(where, set.entry.key, fmt::format("is a section, not a key; set one of its keys: {}", Join(keys)));
  }
  if (!section) {
    section = top == "sweep" ? EmptySweepSection(where) : YamlNode{};
    section->name = section->key = top;
    section->where = section->key_where = where;
  }
  ApplyOverride(*section, std::vector<KeyStep>(set.steps.begin() + 1, set.steps.end()), set.value, where);
}

// ---- the type pass

void CheckStudyType(const Entry& entry) {
  if (entry.type != YamlNode::Type::kScalar)
    Fail(entry.where, entry.key,
         fmt::format("expected {}; got {}", entry.key == "study.kind" ? "a kind" : "a string",
                     Describe(entry.type, entry.text)));
  if (entry.key == "study.kind" && !ParseStudyKind(entry.text)) {
    std::vector<std::string> names;
    for (const StudyKind kind : AllStudyKinds()) names.push_back(StudyKindName(kind));
    Fail(entry.where, entry.key, fmt::format("must be one of {}; got '{}'", Join(names), entry.text));
  }
}

// ---- the range pass

void CheckStudyName(const Entry& entry) {
  const std::string& name = entry.text;
  const bool control = std::any_of(name.begin(), name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\\') != std::string::npos || control)
    Fail(entry.where, entry.key,
         fmt::format("must be usable as a folder name (runs/<name>/): not empty, no '/', got '{}'", name));
}

// ---- table keys: a list of [x, y] rows, each value a number with a unit of its column (or a bare SI number)

constexpr char kTableExample[] = "e.g. [[0 rpm, 0 N*m], [3000 rpm, 120 N*m], [6000 rpm, 400 N*m]]";

// the type pass: `none`, or a list of rows of two scalars each
void CheckTableShape(const Entry& entry) {
  const TableKeySpec& spec = *entry.table;
  const YamlNode& node = entry.node;
  if (node.IsScalar() && Trim(node.text) == "none") return;
  if (!node.IsSequence())
    Fail(entry.where, entry.key,
         fmt::format("expected a list of [{}, {}] rows ({}), [] or none; got {}", spec.x.name, spec.y.name,
                     kTableExample, Describe(node)));
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YamlNode& row = node[i];
    if (!row.IsSequence() || row.size() != 2 || !row[0].IsScalar() || !row[1].IsScalar())
      Fail(row.where, fmt::format("{}[{}]", entry.key, i),
           fmt::format("expected a row [{}, {}] of two numbers with units ({}); got {}", spec.x.name, spec.y.name,
                       kTableExample,
                       row.IsSequence() ? fmt::format("a list of {}", row.size()) : Describe(row)));
  }
}

// One value of a table key read as a number key named `key` (its unit, its range, the warning of a bare number).
KeySpec ColumnSpec(const std::string& key, const TableColumn& column) {
  KeySpec spec;
  spec.key = key;
  spec.kind = ValueKind::kNumber;
  spec.dimension = column.dimension;
  spec.range = column.range;
  spec.get = [](const StudyParameters&) { return KeyValue(); };  // no single default
  spec.set = [](StudyParameters&, KeyValue) {};
  return spec;
}

// the range pass: every value in SI within its column's range, then the rule between the rows
void ReadTableRows(Entry& entry) {
  const TableKeySpec& spec = *entry.table;
  entry.rows.clear();
  if (!entry.node.IsSequence()) return;  // none
  const TableColumn* columns[2] = {&spec.x, &spec.y};
  for (std::size_t i = 0; i < entry.node.size(); ++i) {
    const YamlNode& row = entry.node[i];
    double values[2] = {0, 0};
    for (std::size_t c = 0; c < 2; ++c) {
      const std::string key = fmt::format("{}[{}].{}", entry.key, i, columns[c]->name);
      const KeySpec column = ColumnSpec(key, *columns[c]);
      const KeyReading reading = ReadKeyValue(column, key, row[c], /*check_range=*/true);
      if (const std::optional<std::string> warning = BareNumberWarning(reading)) ReadingWarnings::Add(*warning);
      values[c] = *reading.value;
    }
    entry.rows.emplace_back(values[0], values[1]);
    if (const std::optional<TableRowProblem> problem = FindTableProblem(spec, entry.rows))
      Fail(row[problem->in_x ? 0 : 1].where,
           fmt::format("{}[{}].{}", entry.key, problem->row, problem->in_x ? spec.x.name : spec.y.name),
           problem->message);
  }
}

// ---- the cross-field pass

// the entry that decides a key's value: the last one (--set overrides the file)
const Entry* Decisive(const Collected& collected, std::string_view key) {
  const Entry* found = nullptr;
  for (const Entry& entry : collected.entries)
    if (entry.key == key) found = &entry;
  return found;
}

// Points a core problem at the study: at the offending key when it is set, else at a key the rule involves,
// else at its section, else at the top of the file.
[[noreturn]] void FailProblem(const Collected& collected, const std::string& source, const ParameterProblem& problem) {
  // a bare number beside the rule's limit may be in the wrong unit ("0.3" for a clearance of 0.3 mm)
  if (const Entry* entry = Decisive(collected, problem.key))
    Fail(entry->where, problem.key, problem.message + BareNumberHint(*entry));
  std::vector<std::string> related;
  if (const KeySpec* spec = FindKey(problem.key)) related = spec->related;
  for (const KeySpec& spec : ModelKeys())
    if (spec.key != problem.key && problem.message.find(spec.key) != std::string::npos &&
        std::find(related.begin(), related.end(), spec.key) == related.end())
      related.push_back(spec.key);
  for (const std::string& key : related)
    if (const Entry* entry = Decisive(collected, key))
      Fail(entry->where, problem.key,
           fmt::format("{} (the default; the conflict is with {}, set here)", problem.message, key));
  Location top;
  top.source = source;
  // the innermost section of the key that the file has
  for (std::string_view section = Parent(problem.key); !section.empty(); section = Parent(section)) {
    const auto it = collected.sections.find(std::string(section));
    if (it != collected.sections.end()) {
      top = it->second;
      break;
    }
  }
  Fail(top, problem.key, fmt::format("{} (the default)", problem.message));
}

// ---- the derived defaults

// A derived default (an empty optional that ResolveDerivedDefaults fills in) that comes out degenerate from values
// that each pass their own checks: a ball modulus of 4.9e-324 Pa makes the Hertz constant 0, a ring conductivity
// of 1e308 W/(m*K) makes a heat split NaN. The run would refuse it unlocated; the loader points at the input.
struct DerivedProblem {
  std::string key;                  // the derived key, e.g. "tdb.balls.hertz_constant"
  std::string value;                // as resolved, with its SI unit: "0 N/m^1.5", "nan"
  std::string rule;                 // "finite and > 0"
  std::vector<std::string> inputs;  // the keys it is derived from (core/parameters.cc ResolveDerivedDefaults)
};

std::vector<std::string> MaterialInputs(const std::string& body) {
  return {body + ".thermal_conductivity", body + ".density", body + ".specific_heat"};
}

std::vector<std::string> Concatenated(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Each derived default of `model` resolved and checked: finite and > 0, a heat split finite and in [0, 1]. A key
// the study gives is not looked at (FindProblem checks it).
std::optional<DerivedProblem> FindDerivedProblem(const ModelParameters& model) {
  struct Derivation {
    const char* key;
    bool fraction;  // a heat split: in [0, 1]; else > 0
    std::vector<std::string> inputs;
  };
  static const Derivation derivations[] = {
      {"tdb.inner_ring_inertia", false, {"tdb.inner_ring_mass", "tdb.end_face_outer_diameter", "tdb.bore_diameter"}},
      {"tdb.balls.static_load_rating",
       false,
       {"tdb.balls.diameter", "tdb.balls.count", "tdb.balls.contact_angle", "tdb.pitch_diameter"}},
      {"tdb.balls.hertz_constant",
       false,
       {"materials.ball.elastic_modulus", "materials.ring.elastic_modulus", "materials.ball.poisson_ratio",
        "materials.ring.poisson_ratio", "tdb.balls.diameter", "tdb.balls.count"}},
      {"contact.radial.kappa", false, {"contact.kappa"}},
      {"contact.axial.kappa", false, {"contact.kappa"}},
      {"thermal.rubbing_heat_to_ring", true,
       Concatenated(MaterialInputs("materials.ring"), MaterialInputs("materials.rotor"))},
      {"thermal.bearing_heat_to_balls", true,
       Concatenated(MaterialInputs("materials.ball"), MaterialInputs("materials.ring"))},
  };
  const StudyParameters given{model, {}};
  const StudyParameters resolved{ResolveDerivedDefaults(model), {}};
  for (const Derivation& derivation : derivations) {
    const KeySpec* spec = FindKey(derivation.key);
    if (!spec || spec->get(given)) continue;  // given: not derived
    const double value = spec->get(resolved).value_or(std::numeric_limits<double>::quiet_NaN());
    // kappa may be 0 (no damping), the others must be positive
    const bool zero_ok = derivation.fraction || spec->range.Contains(0.0);
    const bool ok = std::isfinite(value) && (derivation.fraction ? value >= 0 && value <= 1
                                             : zero_ok               ? value >= 0
                                                                     : value > 0);
    if (ok) continue;
    return DerivedProblem{derivation.key,
                          std::isnan(value) ? "NaN" : std::isfinite(value) ? WithSiUnit(*spec, value) : FormatNumber(value),
                          derivation.fraction ? "finite and in [0, 1]" : zero_ok ? "finite and >= 0" : "finite and > 0",
                          derivation.inputs};
  }
  return std::nullopt;
}

std::string DerivedMessage(const DerivedProblem& problem) {
  return fmt::format("makes the derived {} come out {} (it must be {}; it derives from {}): change this value, or "
                     "set {}",
                     problem.key, problem.value, problem.rule, Join(problem.inputs), problem.key);
}

// Points a degenerate derived default at the input that makes it so: of the inputs the study sets, the first
// whose default would mend it, else the first set; the derived key's section when the study sets none.
[[noreturn]] void FailDerived(const Collected& collected, const std::string& source, const StudyParameters& parameters,
                              const DerivedProblem& problem) {
  const Entry* blamed = nullptr;
  for (const std::string& input : problem.inputs) {
    const Entry* entry = Decisive(collected, input);
    if (!entry) continue;
    if (!blamed) blamed = entry;
    const KeySpec* spec = FindKey(input);
    if (!spec) continue;
    StudyParameters mended = parameters;
    spec->set(mended, spec->Default());
    const std::optional<DerivedProblem> after = FindDerivedProblem(mended.model);
    if (!after || after->key != problem.key) {
      blamed = entry;
      break;
    }
  }
  if (blamed) Fail(blamed->where, blamed->key, DerivedMessage(problem));
  FailProblem(collected, source,
              ParameterProblem{problem.key, fmt::format("comes out {} from the defaults (it must be {})", problem.value,
                                                        problem.rule)});
}

// A stiffness written as N/m (or N/m^1.5) says which exponent the writer had in mind; a different exponent
// means the number is in the wrong unit.
void CheckStiffnessUnits(const Collected& collected, const StudyParameters& parameters) {
  for (const KeySpec& spec : ModelKeys()) {
    if (spec.dimension != Dimension::kContactStiffness) continue;
    const Entry* entry = Decisive(collected, spec.key);
    if (!entry || !entry->unit) continue;
    const std::string exponent_key = std::string(Parent(spec.key)) + ".exponent";
    const double exponent = FindKey(exponent_key)->get(parameters).value();
    if (exponent == entry->unit->stiffness_exponent) continue;
    const std::string fix = exponent == 1.0   ? "write it in N/m or N/mm"
                            : exponent == 1.5 ? "write it in N/m^1.5 or N/mm^1.5"
                                              : fmt::format("write it as a bare number in N/m^{}", FormatNumber(exponent));
    Fail(entry->where, spec.key,
         fmt::format("unit '{}' is for the exponent n = {}, but {} is {}: {}", entry->unit->name,
                     FormatNumber(entry->unit->stiffness_exponent), exponent_key, FormatNumber(exponent), fix));
  }
}

// ---- the sweep section

const std::vector<std::string> kSweepParameterFields = {"key", "from", "to", "step", "count", "values"};
constexpr std::size_t kMaxSweepCases = 10000;

std::string ParameterName(std::size_t index) { return fmt::format("sweep.parameters[{}]", index); }

// The keys pass of the sweep section: known names, none twice, and the fields of each parameter.
void CheckSweepKeys(const YamlNode& sweep) {
  CheckKeys(sweep, kSweepKeys);
  for (const YamlNode& item : sweep.children) {
    if (item.name != "parameters" || !item.IsSequence()) continue;
    for (const YamlNode& parameter : item.children)
      if (parameter.IsMap()) CheckKeys(parameter, kSweepParameterFields);
  }
}

// One parameter of the grid with where each of its values was written (for the cross-field messages).
struct ParsedSweepParameter {
  SweepParameter parameter;
  const KeySpec* spec = nullptr;
  std::vector<Location> locations;
};

ParsedSweepParameter ParseSweepParameter(const YamlNode& node, std::size_t index,
                                         const std::vector<ParsedSweepParameter>& before) {
  const std::string name = ParameterName(index);
  const Location& where = node.where;
  if (!node.IsMap())
    Fail(where, name,
         fmt::format("expected a map {{key: ..., values: [...]}} or {{key: ..., from: ..., to: ..., count: ...}}; "
                     "got {}",
                     Describe(node)));
  auto field = [&](const char* field_name) { return node.Find(field_name); };

  // the key: a numeric model key, not varied twice
  const YamlNode* key = field("key");
  if (!key)
    Fail(where, name,
         "key is missing: the model key to vary, e.g. {key: rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, "
         "count: 15}");
  if (!key->IsScalar())
    Fail(key->where, name + ".key",
         fmt::format("expected a model key, e.g. rotor.drop_speed; got {}", Describe(*key)));
  static const ModelKeyUse kSweepUse{/*integers=*/true, /*simulation=*/true, "a sweep varies numbers"};
  const KeySpec* spec = &NumericModelKey(*key, kSweepUse);
  const std::string& model_key = spec->key;
  for (std::size_t j = 0; j < before.size(); ++j)
    if (before[j].parameter.key == model_key)
      Fail(key->where, name + ".key",
           fmt::format("'{}' is already varied by {}; a key varies once", model_key, ParameterName(j)));

  ParsedSweepParameter parsed;
  parsed.parameter.key = model_key;
  parsed.spec = spec;
  std::vector<double>& values = parsed.parameter.values;

  // a list of values
  const YamlNode* list = field("values");
  const char* const range_fields[] = {"from", "to", "step", "count"};
  const YamlNode* first_range = nullptr;
  for (const char* range_field : range_fields)
    if (!first_range) first_range = field(range_field);
  if (list && first_range)
    Fail(first_range->key_where, first_range->key,
         "give either values or a range (from, to and step or count), not both");
  if (list) {
    if (!list->IsSequence())
      Fail(list->where, name + ".values",
           fmt::format("expected a list of values, e.g. values: [1000 rpm, 2000 rpm]; got {}", Describe(*list)));
    if (list->size() == 0) Fail(list->where, name + ".values", "expected at least one value; got an empty list");
    if (list->size() > kMaxSweepCases)
      Fail(list->where, name + ".values",
           fmt::format("has {} values; a sweep has at most {} cases", list->size(), kMaxSweepCases));
    for (const YamlNode& element : list->children) {
      const Location& at = element.where;
      const double value = ModelValue(*spec, element, spec->key);
      for (std::size_t j = 0; j < values.size(); ++j)
        if (values[j] == value)
          Fail(at, name + ".values",
               at.from_set() || parsed.locations[j].from_set()
                   ? fmt::format("{} is listed twice; keep one", WithSiUnit(*spec, value))
                   : fmt::format("{} is listed twice (also at {}); keep one", WithSiUnit(*spec, value),
                                 parsed.locations[j].LineColumn()));
      values.push_back(value);
      parsed.locations.push_back(at);
    }
    return parsed;
  }

  // a range: from, to (both included) and step or count
  const YamlNode* from = field("from");
  const YamlNode* to = field("to");
  const YamlNode* step = field("step");
  const YamlNode* count = field("count");
  if (!first_range) Fail(where, name, "give the values, values: [...], or a range: from, to and step or count");
  if (!from) Fail(where, name, "a range needs from, to and one of step or count; from is missing");
  if (!to) Fail(where, name, "a range needs from, to and one of step or count; to is missing");
  if (step && count) Fail(count->key_where, name + ".count", "give either step or count, not both");
  if (!step && !count) Fail(where, name, "a range needs from, to and one of step or count; give step or count");
  const double low = ModelValue(*spec, *from, spec->key);
  const double high = ModelValue(*spec, *to, spec->key);
  if (!(low < high))
    Fail(from->where, name + ".from",
         fmt::format("must be less than to; got from '{}' = {} and to '{}' = {}", Trim(from->text),
                     WithSiUnit(*spec, low), Trim(to->text), WithSiUnit(*spec, high)));
  const YamlNode* spacing = count ? count : step;
  std::size_t points = 0;
  if (count) {
    const std::optional<double> number = count->IsScalar() ? ParseNumber(count->text) : std::nullopt;
    if (!number || *number != std::floor(*number) || *number < 2)
      Fail(count->where, name + ".count",
           fmt::format("must be an integer >= 2 (the number of values from `from` to `to`, both included); got {}",
                       Describe(*count)));
    if (*number > static_cast<double>(kMaxSweepCases))
      Fail(count->where, name + ".count",
           fmt::format("must be at most {} (a sweep has at most {} cases); got {}", kMaxSweepCases, kMaxSweepCases,
                       count->text));
    points = static_cast<std::size_t>(*number);
    for (std::size_t i = 0; i + 1 < points; ++i)
      values.push_back(low + (high - low) * static_cast<double>(i) / static_cast<double>(points - 1));
    values.push_back(high);
  } else {
    const std::string step_key = name + ".step";
    const KeyReading reading = ReadKeyValue(*spec, step_key, *step, /*check_range=*/false);
    if (reading.unit && reading.unit->offset != 0.0)
      Fail(step->where, step_key,
           fmt::format("a step is a difference: write it in {} (got '{}')", spec->SiUnit(), Trim(reading.text)));
    if (!reading.value) Fail(step->where, step_key, fmt::format("must be a number; got '{}'", Trim(reading.text)));
    const double delta = *reading.value;
    if (!(delta > 0))
      Fail(step->where, step_key,
           fmt::format("must be > 0, got {} (written as '{}')", WithSiUnit(*spec, delta), Trim(reading.text)));
    const double steps = (high - low) / delta;
    const double whole = std::round(steps);
    if (whole < 1 || std::abs(steps - whole) > 1e-9 * whole)
      Fail(step->where, step_key,
           fmt::format("'{}' does not divide to - from ({}): (to - from) / step = {}; choose a step that does, or "
                       "use count",
                       Trim(reading.text), WithSiUnit(*spec, high - low), FormatNumber(steps)));
    if (whole + 1 > static_cast<double>(kMaxSweepCases))
      Fail(step->where, step_key,
           fmt::format("gives {} values; a sweep has at most {} cases", FormatNumber(whole + 1), kMaxSweepCases));
    points = static_cast<std::size_t>(whole) + 1;
    for (std::size_t i = 0; i + 1 < points; ++i) values.push_back(low + delta * static_cast<double>(i));
    values.push_back(high);
  }
  if (spec->kind == ValueKind::kInteger)
    for (const double value : values)
      if (value != std::floor(value))
        Fail(spacing->where, name + (count ? ".count" : ".step"),
             fmt::format("gives the value {} for the integer key {}: choose one that gives whole numbers, or list "
                         "the values",
                         FormatNumber(value), model_key));
  for (std::size_t i = 0; i < values.size(); ++i)
    parsed.locations.push_back(i == 0 ? from->where : i + 1 == values.size() ? to->where : spacing->where);
  return parsed;
}

// the scalar settings of the sweep section: not model keys, but read the same way
KeySpec SweepSettingSpec(const char* key, ValueKind kind, double low, bool low_open) {
  KeySpec spec;
  spec.key = key;
  spec.kind = kind;
  spec.dimension = Dimension::kAngularSpeed;
  spec.range = Range{low, low_open, std::numeric_limits<double>::infinity(), true, {}};
  return spec;
}

// The sweep section after the model sections' ranges: the parameters and settings, then every case's
// cross-field rules (each case is a study of its own).
SweepDefinition ParseSweep(const Collected& collected, const Location& kind_location, const StudyParameters& base) {
  const YamlNode* parameters = collected.sweep ? collected.sweep->Find("parameters") : nullptr;
  if (!parameters) {
    if (collected.sweep)
      Fail(collected.sweep->key_where, "sweep.parameters",
           "is missing: a sweep varies one or two model keys, e.g. parameters: [{key: rotor.drop_speed, from: 1000 "
           "rpm, to: 8000 rpm, count: 15}]");
    Fail(kind_location, "study.kind",
         "a sweep needs a sweep section: the keys it varies, e.g. sweep: {parameters: [{key: rotor.drop_speed, "
         "from: 1000 rpm, to: 8000 rpm, count: 15}]}");
  }
  const YamlNode& list = *parameters;
  if (!list.IsSequence())
    Fail(list.where, "sweep.parameters",
         fmt::format("expected a list of one or two parameters, e.g. [{{key: rotor.drop_speed, values: [1000 rpm, "
                     "2000 rpm]}}]; got {}",
                     Describe(list)));
  if (list.size() == 0) Fail(list.where, "sweep.parameters", "expected one or two parameters; got an empty list");
  if (list.size() > 2)
    Fail(list[2].where, ParameterName(2),
         fmt::format("at most two keys vary in a sweep (the grid is their product); got {}", list.size()));
  std::vector<ParsedSweepParameter> parsed;
  for (std::size_t i = 0; i < list.size(); ++i) parsed.push_back(ParseSweepParameter(list[i], i, parsed));
  if (parsed.size() == 2 &&
      parsed[0].parameter.values.size() * parsed[1].parameter.values.size() > kMaxSweepCases)
    Fail(list[1].where, ParameterName(1),
         fmt::format("the grid has {} x {} = {} cases; a sweep has at most {}", parsed[0].parameter.values.size(),
                     parsed[1].parameter.values.size(),
                     parsed[0].parameter.values.size() * parsed[1].parameter.values.size(), kMaxSweepCases));

  SweepDefinition sweep;
  for (const ParsedSweepParameter& p : parsed) sweep.parameters.push_back(p.parameter);
  if (const YamlNode* item = collected.sweep->Find("limit_speed_tolerance")) {
    static const KeySpec spec = SweepSettingSpec("sweep.limit_speed_tolerance", ValueKind::kNumber, 0, true);
    sweep.limit_speed_tolerance = *ReadKeyValue(spec, spec.key, *item, true).value;
  }
  std::optional<double> spectrum;
  if (const YamlNode* item = collected.sweep->Find("spectrum_max_frequency")) {
    static const KeySpec spec =
        SweepSettingSpec("sweep.spectrum_max_frequency", ValueKind::kDerivedNumber, 0, false);
    spectrum = ReadKeyValue(spec, spec.key, *item, true).value;
  }
  // default: 1.5 x the largest drop speed of the grid
  double fastest = base.model.rotor.drop_speed;
  for (const SweepParameter& p : sweep.parameters)
    if (p.key == "rotor.drop_speed") fastest = *std::max_element(p.values.begin(), p.values.end());
  sweep.spectrum_max_frequency = spectrum ? *spectrum : 1.5 * fastest;

  // every case is a valid study: its cross-field rules, pointed at the value that makes the case
  const std::size_t outer = parsed[0].parameter.values.size();
  const std::size_t inner = parsed.size() > 1 ? parsed[1].parameter.values.size() : 1;
  for (std::size_t i = 0; i < outer; ++i) {
    for (std::size_t j = 0; j < inner; ++j) {
      StudyParameters parameters_of_case = base;
      std::vector<std::string> overrides;
      const std::size_t value_index[2] = {i, j};
      for (std::size_t k = 0; k < parsed.size(); ++k) {
        const double value = parsed[k].parameter.values[value_index[k]];
        parsed[k].spec->set(parameters_of_case, value);
        overrides.push_back(fmt::format("{} = {}", parsed[k].parameter.key, WithSiUnit(*parsed[k].spec, value)));
      }
      std::optional<ParameterProblem> problem = FindProblem(parameters_of_case.model);
      if (!problem) problem = FindProblem(parameters_of_case.options);
      if (!problem) problem = FindRunProblem(parameters_of_case.model, parameters_of_case.options);
      if (!problem)
        if (const auto derived = FindDerivedProblem(parameters_of_case.model))
          problem = ParameterProblem{derived->key, fmt::format("comes out {} (it must be {}; it derives from {})",
                                                                derived->value, derived->rule, Join(derived->inputs))};
      if (!problem) continue;
      std::size_t culprit = 0;
      for (std::size_t k = 0; k < parsed.size(); ++k)
        if (parsed[k].parameter.key == problem->key ||
            problem->message.find(parsed[k].parameter.key) != std::string::npos) {
          culprit = k;
          break;
        }
      Fail(parsed[culprit].locations[value_index[culprit]], problem->key,
           fmt::format("{} (in sweep case {} of {}: {})", problem->message, i * inner + j, outer * inner,
                       Join(overrides)));
    }
  }
  return sweep;
}

Study Validate(const YAML::Node& yaml, std::string_view yaml_text, const std::string& source,
               const std::string& default_name, const std::vector<std::string>& texts) {
  // syntax of the overrides (the file's syntax was checked when it was parsed)
  std::vector<Override> overrides;
  for (const std::string& text : texts) overrides.push_back(ParseOverride(text, source));

  // keys
  const YamlNode root = ReadYamlTree(yaml, source, yaml_text);
  Collected collected;
  if (root.IsMap()) {
    Flatten(root, &collected);
  } else if (!root.IsNull()) {
    Fail(root.where, "study file",
         fmt::format("a study is a map of sections ({}, ...), got {}", "study, rotor, tdb, contact", Describe(root)));
  }
  std::map<std::string, const Entry*> first_seen;
  for (const Entry& entry : collected.entries) {
    const auto [it, inserted] = first_seen.emplace(entry.key, &entry);
    if (!inserted)
      Fail(entry.key_location, entry.key,
           fmt::format("set twice (first at {}); keep one", it->second->key_location.LineColumn()));
  }
  for (Override& set : overrides) {
    if (set.in_section) {
      ApplySectionOverride(set, &collected);
      continue;
    }
    CheckOverrideKey(set.entry);
    collected.entries.push_back(std::move(set.entry));
  }
  if (collected.sweep) CheckSweepKeys(*collected.sweep);
  for (Entry& entry : collected.entries) entry.spec = FindKey(entry.key);

  // types: the kind first, as it decides what the rest of the file means
  for (const Entry& entry : collected.entries)
    if (entry.key == "study.kind") CheckStudyType(entry);
  Study study;
  Location kind_location;
  kind_location.source = source;
  if (const Entry* kind_entry = Decisive(collected, "study.kind")) {
    study.kind = *ParseStudyKind(kind_entry->text);
    kind_location = kind_entry->where;
  }
  if (study.kind != StudyKind::kSweep && collected.sweep)
    Fail(collected.sweep->key_where, "sweep",
         fmt::format("the sweep section is for study.kind 'sweep', and this study is of kind '{}' (set "
                     "study.kind: sweep, or remove the section)",
                     StudyKindName(study.kind)));
  if (study.kind != StudyKind::kOptimize && collected.optimize)
    Fail(collected.optimize->key_where, "optimize",
         fmt::format("the optimize section is for study.kind 'optimize', and this study is of kind '{}'",
                     StudyKindName(study.kind)));
  if (study.kind == StudyKind::kOptimize && !collected.optimize)
    Fail(kind_location, "optimize", "a study of kind optimize needs an optimize section (`tdb init --kind optimize`)");
  if (study.kind != StudyKind::kCalibrate && collected.calibrate)
    Fail(collected.calibrate->key_where, "calibrate",
         fmt::format("the calibrate section is for study.kind 'calibrate', and this study is of kind '{}'",
                     StudyKindName(study.kind)));
  if (study.kind == StudyKind::kCalibrate && !collected.calibrate)
    Fail(kind_location, "calibrate",
         "a study of kind calibrate needs a calibrate section (`tdb init --kind calibrate`)");
  for (Entry& entry : collected.entries) {
    if (entry.is_section)
      Fail(entry.where, entry.key,
           fmt::format("is a section: expected its keys beneath it ({}), got {}", ChildrenOf(entry.key),
                       Describe(entry.type, entry.text)));
    if (entry.spec) {
      CheckType(entry);
    } else if (entry.table) {
      CheckTableShape(entry);
    } else {
      CheckStudyType(entry);
    }
  }

  // units
  for (Entry& entry : collected.entries)
    if (entry.spec) CheckUnit(entry);

  // ranges
  for (Entry& entry : collected.entries) {
    if (entry.spec) {
      CheckRange(entry);
    } else if (entry.table) {
      ReadTableRows(entry);
    } else if (entry.key == "study.name") {
      CheckStudyName(entry);
    }
  }
  // valid, but a bare number that reads as an odd value in SI and a usual one in another unit (of the value that
  // counts: a file's value that --set replaces is not used)
  for (const Entry& entry : collected.entries) {
    if (Decisive(collected, entry.key) != &entry) continue;
    if (const std::optional<std::string> warning = BareNumberWarning(entry)) ReadingWarnings::Add(*warning);
  }

  // the typed structs
  study.name = default_name;
  for (const Entry& entry : collected.entries) {
    if (entry.spec) {
      entry.spec->set(study.parameters, entry.value);
    } else if (entry.table) {
      entry.table->set(study.parameters, entry.rows);
    } else if (entry.key == "study.name") {
      study.name = entry.text;
    } else if (entry.key == "study.description") {
      study.description = entry.text;
    }
  }
  if (!Decisive(collected, "study.name")) {
    Entry name;
    name.key = "study.name";
    name.text = default_name;
    name.where.source = source;
    CheckStudyName(name);
  }

  // valid, but likely a mistake: the rigid rotor's lower TDB has keys of its own (tdb.lower.*, the paper's
  // defaults), so a tdb.* key given without its tdb.lower.* twin changes the upper bearing only (the axial
  // clearance aside: the lower TDB's is never closed)
  if (study.parameters.model.rotor.configuration == RotorConfiguration::kRigidRotor) {
    std::string upper_only;
    for (const Entry& entry : collected.entries) {
      if (!entry.spec || entry.key.rfind("tdb.", 0) != 0 || entry.key.rfind("tdb.lower.", 0) == 0) continue;
      if (entry.key == "tdb.axial_clearance") continue;  // the lower TDB takes no axial load
      if (Decisive(collected, entry.key) != &entry) continue;
      if (Decisive(collected, "tdb.lower." + entry.key.substr(4))) continue;
      upper_only += (upper_only.empty() ? "" : ", ") + entry.key + " (" + entry.key_location.Prefix() + ")";
    }
    if (!upper_only.empty())
      ReadingWarnings::Add(source + ": rotor.configuration = rigid_rotor: these keys set the upper TDB only, the lower "
                           "one keeps its own value (tdb.lower.*, by default the paper's): " + upper_only +
                           "; give tdb.lower.* as well where both bearings change");
  }

  // cross-field rules
  CheckStiffnessUnits(collected, study.parameters);
  if (auto problem = FindProblem(study.parameters.model)) FailProblem(collected, source, *problem);
  if (auto problem = FindProblem(study.parameters.options)) FailProblem(collected, source, *problem);
  if (!FindProblem(study.parameters.model) && !FindProblem(study.parameters.options))
    if (auto problem = FindRunProblem(study.parameters.model, study.parameters.options))
      FailProblem(collected, source, *problem);
  if (auto problem = FindDerivedProblem(study.parameters.model))
    FailDerived(collected, source, study.parameters, *problem);

  // the section of the kind (a sweep's values are values of model keys; each case is checked as a study of its
  // own)
  if (study.kind == StudyKind::kSweep) study.sweep = ParseSweep(collected, kind_location, study.parameters);
  if (study.kind == StudyKind::kOptimize) study.optimize = ParseOptimizeSection(*collected.optimize, study.parameters);
  if (study.kind == StudyKind::kCalibrate)
    study.calibrate = ParseCalibrateSection(*collected.calibrate, source, study.parameters);
  // the two-bearing rotor runs single drops so far (issue 18): a sweep, optimization or calibration of it would
  // quietly be the single-plane model's
  if (study.kind != StudyKind::kSimulate &&
      study.parameters.model.rotor.configuration == RotorConfiguration::kRigidRotor) {
    Location where;
    where.source = source;
    if (const Entry* entry = Decisive(collected, "rotor.configuration")) where = entry->where;
    Fail(where, "rotor.configuration",
         fmt::format("rigid_rotor runs in studies of kind simulate only, for now (this one is of kind '{}'); "
                     "sweeps, optimizations and calibrations take the single-plane model",
                     StudyKindName(study.kind)));
  }
  return study;
}

// The study of a text, every pass run (LoadStudyText collects its warnings).
Study LoadValidated(std::string_view file_text, const std::string& source, const std::string& default_name,
                    const std::vector<std::string>& overrides) {
  // UTF-8 throughout (a byte-order mark at the start is dropped): a stray byte would reach the JSON of a run
  const std::string text(WithoutByteOrderMark(file_text));
  CheckUtf8(text, source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw InputError(fmt::format("{}: YAML syntax error: {}", MarkLocation(source, error.mark).Prefix(), error.msg));
  }
  // a file with nothing in it is a mistake (a truncated copy, the wrong file), not a request for the defaults
  if (root.IsNull() || (root.IsMap() && root.size() == 0))
    throw InputError(fmt::format("{}:1:1: the study is empty: it sets no key{}; a study sets at least study.kind "
                                 "(`tdb init` writes one with every key)",
                                 source, text.find_first_not_of(" \t\r\n") == std::string::npos
                                             ? ""
                                             : " (only comments, or an empty document)"));
  try {
    return Validate(root, text, source, default_name, overrides);
  } catch (const YAML::Exception& error) {
    // yaml-cpp may still complain while the tree is walked (e.g. an alias it cannot follow)
    throw InputError(fmt::format("{}: YAML error: {}", MarkLocation(source, error.mark).Prefix(), error.msg));
  }
}

}  // namespace

std::string SuggestKey(std::string_view unknown_key) {
  std::vector<std::string> candidates(std::begin(kStudyKeys), std::end(kStudyKeys));
  for (const KeySpec& spec : ModelKeys()) candidates.push_back(spec.key);
  for (const TableKeySpec& spec : TableKeys()) candidates.push_back(spec.key);
  for (const std::string& group : Groups()) candidates.push_back(group);
  for (const StudyKind kind : AllStudyKinds())
    if (kind != StudyKind::kSimulate) candidates.push_back(StudyKindName(kind));
  for (const std::string& key : kSweepKeys) candidates.push_back("sweep." + key);

  return SuggestDottedKey(unknown_key, candidates);
}

Study LoadStudyText(std::string_view file_text, const std::string& source, const std::string& default_name,
                    const std::vector<std::string>& overrides, std::vector<std::string>* warnings) {
  ReadingWarnings collected;
  Study study = LoadValidated(file_text, source, default_name, overrides);
  if (warnings) *warnings = collected.warnings();
  return study;
}

Study LoadStudyFile(const std::string& path, const std::vector<std::string>& overrides,
                    std::vector<std::string>* warnings) {
  const std::string text = ReadBoundedFile(path, kMaxStudyFileBytes, "a study file");
  return LoadStudyText(text, path, std::filesystem::path(path).stem().string(), overrides, warnings);
}

Study LoadEmbeddedDefaultStudy(const std::vector<std::string>& overrides, std::vector<std::string>* warnings) {
  return LoadStudyText(EmbeddedDefaultStudyText(), kEmbeddedStudySource, EmbeddedDefaultStudyName(), overrides,
                       warnings);
}

}  // namespace tdb::cli
