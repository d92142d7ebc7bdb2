#include "cli/study_loader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "cli/calibrate_section.h"
#include "cli/optimize_study.h"
#include "cli/embedded_study.h"
#include "study/units.h"

namespace tdb::cli {
namespace {

// ---- what a study may contain besides the model keys

const char* const kStudyKeys[] = {"study.name", "study.kind", "study.description"};

struct KindInfo {
  StudyKind kind;
  const char* name;
  const char* arrives_with;  // the issue that brings it; empty when available
};
const KindInfo kKinds[] = {
    {StudyKind::kSimulate, "simulate", ""},
    {StudyKind::kSweep, "sweep", ""},
    {StudyKind::kOptimize, "optimize", ""},
    {StudyKind::kCalibrate, "calibrate", ""},
};

// the top-level sections in the order a study lists them (for messages)
const char* const kTopLevelSections[] = {"study",   "rotor",       "tdb",        "contact", "materials", "thermal",
                                         "environment", "simulation", "sweep", "optimize", "calibrate"};

bool IsStudyKey(std::string_view key) {
  return std::find(std::begin(kStudyKeys), std::end(kStudyKeys), key) != std::end(kStudyKeys);
}

const KindInfo* FindKind(std::string_view name) {
  for (const KindInfo& info : kKinds)
    if (name == info.name) return &info;
  return nullptr;
}

// a section that belongs to a kind other than simulate (its keys arrive with that kind's issue)
const KindInfo* KindOfSection(std::string_view key) {
  const std::string_view top = key.substr(0, key.find('.'));
  const KindInfo* info = FindKind(top);
  return info && info->kind != StudyKind::kSimulate ? info : nullptr;
}

bool IsLeaf(std::string_view key) { return FindKey(key) != nullptr || IsStudyKey(key); }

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
    return all;
  }();
  return groups;
}

bool IsGroup(std::string_view key) {
  const auto& groups = Groups();
  return std::find(groups.begin(), groups.end(), key) != groups.end();
}

std::string_view LastComponent(std::string_view key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

std::string_view Parent(std::string_view key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string_view() : key.substr(0, dot);
}

// optimal string alignment distance: edits, with a swap of two neighbours counted as one ("clearnace")
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

// how many edits still count as a misspelling of a word this long
std::size_t Tolerance(std::size_t length) { return std::clamp<std::size_t>(length / 4, 1, 3); }

// ---- locations and messages

struct Location {
  std::string source;
  int line = 1;  // 1-based
  int column = 1;
  std::string set_text;  // a --set override: its "KEY=VALUE"

  bool from_set() const { return !set_text.empty(); }
  std::string Prefix() const {
    return from_set() ? "--set " + set_text : fmt::format("{}:{}:{}", source, line, column);
  }
  std::string LineColumn() const { return fmt::format("{}:{}", line, column); }
};

Location At(const std::string& source, const YAML::Mark& mark) {
  Location location;
  location.source = source;
  // yaml-cpp marks are 0-based; a node without a position has -1
  if (mark.line >= 0) {
    location.line = mark.line + 1;
    location.column = mark.column + 1;
  }
  return location;
}

[[noreturn]] void Fail(const Location& where, std::string_view key, std::string_view message) {
  throw InputError(fmt::format("{}: {}: {}", where.Prefix(), key, message));
}

std::string Join(const std::vector<std::string>& items, std::string_view separator = ", ") {
  std::string joined;
  for (const std::string& item : items) {
    if (!joined.empty()) joined += separator;
    joined += item;
  }
  return joined;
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
  return Join(children);
}

std::string UnknownKeyMessage(const std::string& key) {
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

// ---- the entries of a study: one per key set in the file or by --set

enum class Shape { kScalar, kNull, kMap, kSequence };

std::string DescribeShape(Shape shape, const std::string& text) {
  switch (shape) {
    case Shape::kScalar: return fmt::format("'{}'", text);
    case Shape::kNull: return "nothing";
    case Shape::kMap: return "a map";
    case Shape::kSequence: return "a list";
  }
  return "?";
}

struct Entry {
  std::string key;
  Location key_location;
  Location value_location;
  Shape shape = Shape::kNull;
  std::string text;         // the scalar as written
  bool is_section = false;  // a known section given something other than a map
  // filled by the passes
  const KeySpec* spec = nullptr;  // nullptr for study.*
  std::optional<NumberWithUnit> number;
  const Unit* unit = nullptr;
  KeyValue value;  // SI
  YAML::Node node;  // a --set value as YAML read it (the sweep section takes lists and maps)
};

Shape ShapeOf(const YAML::Node& node) {
  if (node.IsMap()) return Shape::kMap;
  if (node.IsSequence()) return Shape::kSequence;
  if (node.IsScalar()) return Shape::kScalar;
  return Shape::kNull;
}

Entry MakeEntry(const std::string& key, const Location& key_location, const YAML::Node& value,
                const std::string& source) {
  Entry entry;
  entry.key = key;
  entry.key_location = key_location;
  // an empty value has no position of its own (yaml-cpp puts it after the key's line): point at its key
  entry.value_location = value.IsNull() || value.Mark().line < 0 ? key_location : At(source, value.Mark());
  entry.shape = ShapeOf(value);
  if (entry.shape == Shape::kScalar) entry.text = value.Scalar();
  return entry;
}

struct KindSection {
  std::string key;
  Location location;
  const KindInfo* kind;
};

// One key of the sweep section, as the file or a --set wrote it (checked by the sweep passes below).
struct SweepItem {
  std::string name;  // below "sweep.", e.g. "parameters"
  Location key_location;
  Location value_location;
  YAML::Node value;
  std::string Key() const { return "sweep." + name; }
};

// All that the passes collect from the file and the overrides.
struct Collected {
  std::vector<Entry> entries;  // file entries in document order, then --set entries in command-line order
  std::map<std::string, Location> sections;  // where each section of the file starts
  std::vector<KindSection> kind_sections;
  std::vector<SweepItem> sweep_items;      // file items in document order, then --set items
  std::optional<Location> sweep_section;  // where the sweep section starts
  YAML::Node optimize_node;                  // the optimize section (cli/optimize_study.cc parses it)
  std::optional<Location> optimize_section;  // where it starts
  YAML::Node calibrate_node;                  // the calibrate section (cli/calibrate_run.cc parses it)
  std::optional<Location> calibrate_section;  // where it starts
};

const char* const kSweepKeys[] = {"parameters", "limit_speed_tolerance", "spectrum_max_frequency"};

SweepItem MakeSweepItem(const std::string& name, const Location& key_location, const YAML::Node& value,
                        const std::string& source) {
  SweepItem item{name, key_location, key_location, value};
  if (!value.IsNull() && value.Mark().line >= 0) item.value_location = At(source, value.Mark());
  return item;
}

// the sweep section, nested ("sweep: {parameters: ...}") or dotted ("sweep.parameters: ..."): kept as YAML,
// as its parameters are lists of maps
void CollectSweep(const std::string& key, const Location& key_location, const YAML::Node& value,
                  const std::string& source, Collected* out) {
  if (!out->sweep_section) out->sweep_section = key_location;
  if (key != "sweep") {
    out->sweep_items.push_back(MakeSweepItem(key.substr(std::string("sweep.").size()), key_location, value, source));
    return;
  }
  if (value.IsNull()) return;
  if (!value.IsMap()) {
    std::vector<std::string> keys(std::begin(kSweepKeys), std::end(kSweepKeys));
    Fail(MakeSweepItem(key, key_location, value, source).value_location, key,
         fmt::format("is a section: expected its keys beneath it ({}), got {}", Join(keys),
                     DescribeShape(ShapeOf(value), value.IsScalar() ? value.Scalar() : "")));
  }
  for (auto it = value.begin(); it != value.end(); ++it) {
    const Location child_location = At(source, it->first.Mark());
    if (!it->first.IsScalar()) Fail(child_location, key, "a key must be a plain name, got a map or list");
    out->sweep_items.push_back(MakeSweepItem(it->first.Scalar(), child_location, it->second, source));
  }
}

void Flatten(const YAML::Node& map, const std::string& prefix, const std::string& source, Collected* out) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const Location key_location = At(source, it->first.Mark());
    if (!it->first.IsScalar())
      Fail(key_location, prefix.empty() ? "study file" : prefix, "a key must be a plain name, got a map or list");
    const std::string name = it->first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (key == "sweep" || key.rfind("sweep.", 0) == 0) {
      CollectSweep(key, key_location, it->second, source, out);
      continue;
    }
    if (key == "optimize" || key.rfind("optimize.", 0) == 0) {
      if (key != "optimize") Fail(key_location, key, "write the optimize section nested (optimize: {...})");
      out->optimize_section = key_location;
      out->optimize_node = it->second;
      continue;
    }
    if (key == "calibrate" || key.rfind("calibrate.", 0) == 0) {
      if (key != "calibrate") Fail(key_location, key, "write the calibrate section nested (calibrate: {...})");
      out->calibrate_section = key_location;
      out->calibrate_node = it->second;
      continue;
    }
    if (const KindInfo* kind = KindOfSection(key)) {
      // its contents arrive with that kind's issue: not checked here
      out->kind_sections.push_back({key, key_location, kind});
      continue;
    }
    if (IsLeaf(key)) {
      out->entries.push_back(MakeEntry(key, key_location, it->second, source));
      continue;
    }
    if (IsGroup(key)) {
      out->sections.emplace(key, key_location);
      if (it->second.IsMap()) {
        Flatten(it->second, key, source, out);
      } else if (!it->second.IsNull()) {  // an empty section is fine
        Entry entry = MakeEntry(key, key_location, it->second, source);
        entry.is_section = true;
        out->entries.push_back(std::move(entry));
      }
      continue;
    }
    Fail(key_location, key, UnknownKeyMessage(key));
  }
}

std::string Trim(std::string_view text) {
  auto is_space = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return std::string(text);
}

// --set KEY=VALUE: the value is a YAML scalar (so `0.3 mm`, `true`, `palmgren`, `"0.3 mm"` all work)
Entry ParseOverride(const std::string& text) {
  const std::size_t equals = text.find('=');
  const std::string key = Trim(text.substr(0, std::min(equals, text.size())));
  if (equals == std::string::npos || key.empty())
    throw InputError(fmt::format("--set {}: expected KEY=VALUE, e.g. --set tdb.radial_clearance=\"0.3 mm\"", text));
  const std::string value_text = text.substr(equals + 1);
  Location location;
  location.set_text = text;
  Entry entry;
  entry.key = key;
  entry.key_location = location;
  entry.value_location = location;
  if (key == "study.name" || key == "study.description") {
    // free text: taken as written, not as YAML
    entry.shape = Shape::kScalar;
    entry.text = value_text;
    return entry;
  }
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& error) {
    Fail(location, key, fmt::format("cannot read the value: {}", error.msg));
  }
  entry.shape = ShapeOf(value);
  if (entry.shape == Shape::kScalar) entry.text = value.Scalar();
  entry.node = value;
  return entry;
}

void CheckOverrideKey(const Entry& entry) {
  if (entry.key == "calibrate" || entry.key.rfind("calibrate.", 0) == 0)
    Fail(entry.key_location, entry.key, "the calibrate section cannot be set with --set: edit the study file");
  if (entry.key == "optimize" || entry.key.rfind("optimize.", 0) == 0)
    Fail(entry.key_location, entry.key, "the optimize section cannot be set with --set: edit the study file");
  if (const KindInfo* kind = KindOfSection(entry.key))
    Fail(entry.key_location, entry.key,
         fmt::format("the {} section is not available in this version of tdb (it arrives with {})", kind->name,
                     kind->arrives_with));
  if (IsLeaf(entry.key)) return;
  if (IsGroup(entry.key)) {
    const std::string children = ChildrenOf(entry.key);
    Fail(entry.key_location, entry.key,
         fmt::format("is a section, not a key; set one of its keys: {}", children));
  }
  Fail(entry.key_location, entry.key, UnknownKeyMessage(entry.key));
}

// ---- the type pass

std::string Lower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

// YAML 1.1 booleans, as yaml-cpp reads them
std::optional<bool> ParseBool(std::string_view text) {
  const std::string lower = Lower(text);
  if (lower == "true" || lower == "yes" || lower == "on") return true;
  if (lower == "false" || lower == "no" || lower == "off") return false;
  return std::nullopt;
}

std::string ExpectedNumber(const KeySpec& spec) {
  std::string expected;
  if (spec.kind == ValueKind::kInteger) {
    expected = "an integer";
  } else if (spec.dimension == Dimension::kDimensionless) {
    expected = "a number";
  } else {
    expected = fmt::format("a number in {} or a string '<number> <unit>' ({})", spec.SiUnit(),
                           JoinedUnitNamesFor(spec.dimension));
  }
  if (spec.kind == ValueKind::kDerivedNumber) expected += ", or 'derived'";
  return expected;
}

void CheckModelType(Entry& entry) {
  const KeySpec& spec = *entry.spec;
  if (spec.kind == ValueKind::kBool) {
    const std::optional<bool> value = entry.shape == Shape::kScalar ? ParseBool(entry.text) : std::nullopt;
    if (!value) Fail(entry.value_location, entry.key,
                     fmt::format("expected true or false, got {}", DescribeShape(entry.shape, entry.text)));
    entry.value = *value ? 1.0 : 0.0;
    return;
  }
  if (spec.kind == ValueKind::kEnum) {
    const std::string allowed = Join(spec.enum_names, ", ");
    if (entry.shape != Shape::kScalar)
      Fail(entry.value_location, entry.key,
           fmt::format("expected one of {}; got {}", allowed, DescribeShape(entry.shape, entry.text)));
    for (std::size_t i = 0; i < spec.enum_names.size(); ++i) {
      if (spec.enum_names[i] == entry.text) {
        entry.value = static_cast<double>(i);
        return;
      }
    }
    if (ParseNumber(entry.text))
      Fail(entry.value_location, entry.key, fmt::format("expected one of {}; got the number {}", allowed, entry.text));
    std::string hint;
    for (const std::string& name : spec.enum_names)
      if (EditDistance(entry.text, name) <= Tolerance(name.size())) hint = fmt::format("; did you mean '{}'?", name);
    Fail(entry.value_location, entry.key, fmt::format("must be one of {}; got '{}'{}", allowed, entry.text, hint));
  }
  // numbers
  if (entry.shape != Shape::kScalar)
    Fail(entry.value_location, entry.key,
         fmt::format("expected {}; got {}", ExpectedNumber(spec), DescribeShape(entry.shape, entry.text)));
  if (spec.kind == ValueKind::kDerivedNumber && entry.text == "derived") {
    entry.value = std::nullopt;
    return;
  }
  if (ParseBool(entry.text))
    Fail(entry.value_location, entry.key,
         fmt::format("expected {}; got the boolean '{}'", ExpectedNumber(spec), entry.text));
  entry.number = SplitNumberAndUnit(entry.text);
  if (!entry.number)
    Fail(entry.value_location, entry.key, fmt::format("expected {}; got '{}'", ExpectedNumber(spec), entry.text));
  if (spec.kind == ValueKind::kInteger && entry.number->number != std::floor(entry.number->number))
    Fail(entry.value_location, entry.key, fmt::format("must be an integer, got {}", entry.text));
}

void CheckStudyType(const Entry& entry) {
  if (entry.shape != Shape::kScalar)
    Fail(entry.value_location, entry.key,
         fmt::format("expected {}; got {}", entry.key == "study.kind" ? "a kind" : "a string",
                     DescribeShape(entry.shape, entry.text)));
  if (entry.key == "study.kind" && !FindKind(entry.text)) {
    std::vector<std::string> names;
    for (const KindInfo& info : kKinds) names.push_back(info.name);
    Fail(entry.value_location, entry.key, fmt::format("must be one of {}; got '{}'", Join(names), entry.text));
  }
}

// ---- the unit pass

void CheckUnit(Entry& entry) {
  const KeySpec& spec = *entry.spec;
  if (!entry.number) return;  // not a number kind, or 'derived'
  const std::string& unit_name = entry.number->unit;
  if (unit_name.empty()) {
    entry.value = entry.number->number;  // a bare number is SI
    return;
  }
  if (spec.dimension == Dimension::kDimensionless)
    Fail(entry.value_location, entry.key,
         fmt::format("is a plain number: write it without a unit (got unit '{}')", unit_name));
  const std::string allowed = JoinedUnitNamesFor(spec.dimension);
  entry.unit = FindUnit(unit_name);
  if (!entry.unit)
    Fail(entry.value_location, entry.key,
         fmt::format("unknown unit '{}'; {} is {}: use {} (or a bare number in {})", unit_name, entry.key,
                     DimensionDescription(spec.dimension), allowed, spec.SiUnit()));
  const std::vector<std::string_view> names = UnitNamesFor(spec.dimension);
  if (std::find(names.begin(), names.end(), entry.unit->name) == names.end())
    Fail(entry.value_location, entry.key,
         fmt::format("unit '{}' is for {}, but {} is {}: use {}", unit_name,
                     DimensionDescription(entry.unit->dimension), entry.key, DimensionDescription(spec.dimension),
                     allowed));
  entry.value = ToSi(*entry.unit, entry.number->number_text);
  if (!entry.value)
    Fail(entry.value_location, entry.key, fmt::format("'{}' is beyond the range of a number", Trim(entry.text)));
}

// ---- the range pass

void CheckRange(const Entry& entry) {
  const KeySpec& spec = *entry.spec;
  if (!entry.value || spec.kind == ValueKind::kBool || spec.kind == ValueKind::kEnum) return;
  const double value = *entry.value;
  if (spec.range.Contains(value)) return;
  std::string got = FormatNumber(value);
  if (!spec.SiUnit().empty()) got += " " + std::string(spec.SiUnit());
  if (entry.unit && entry.unit->name != spec.SiUnit()) got += fmt::format(" (written as '{}')", Trim(entry.text));
  Fail(entry.value_location, entry.key, fmt::format("must be {}, got {}", spec.range.Describe(spec.SiUnit()), got));
}

void CheckStudyName(const Entry& entry) {
  const std::string& name = entry.text;
  const bool control = std::any_of(name.begin(), name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
  });
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\\') != std::string::npos || control)
    Fail(entry.value_location, entry.key,
         fmt::format("must be usable as a folder name (runs/<name>/): not empty, no '/', got '{}'", name));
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
  if (const Entry* entry = Decisive(collected, problem.key)) Fail(entry->value_location, problem.key, problem.message);
  std::vector<std::string> related;
  if (const KeySpec* spec = FindKey(problem.key)) related = spec->related;
  for (const KeySpec& spec : ModelKeys())
    if (spec.key != problem.key && problem.message.find(spec.key) != std::string::npos &&
        std::find(related.begin(), related.end(), spec.key) == related.end())
      related.push_back(spec.key);
  for (const std::string& key : related)
    if (const Entry* entry = Decisive(collected, key))
      Fail(entry->value_location, problem.key,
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
    Fail(entry->value_location, spec.key,
         fmt::format("unit '{}' is for the exponent n = {}, but {} is {}: {}", entry->unit->name,
                     FormatNumber(entry->unit->stiffness_exponent), exponent_key, FormatNumber(exponent), fix));
  }
}

// ---- the sweep section

const char* const kSweepParameterFields[] = {"key", "from", "to", "step", "count", "values"};
constexpr std::size_t kMaxSweepCases = 10000;

std::string ParameterName(std::size_t index) { return fmt::format("sweep.parameters[{}]", index); }

template <std::size_t N>
std::string UnknownNameMessage(std::string_view section, std::string_view name, const char* const (&names)[N]) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const char* candidate : names) {
    const std::size_t distance = EditDistance(name, candidate);
    if (distance <= Tolerance(std::string_view(candidate).size()) && distance < best_distance)
      best = candidate, best_distance = distance;
  }
  if (!best.empty()) return fmt::format("unknown key; did you mean '{}.{}'?", section, best);
  return fmt::format("unknown key; the keys of '{}' are: {}", section,
                     Join(std::vector<std::string>(std::begin(names), std::end(names))));
}

// where a node inside a sweep item is: a --set item has one location for all of it; an empty value points at
// its key
Location NodeLocation(const std::string& source, const SweepItem& item, const YAML::Node& node,
                      const Location& fallback) {
  if (item.key_location.from_set()) return item.key_location;
  if (!node.IsDefined() || node.IsNull() || node.Mark().line < 0) return fallback;
  return At(source, node.Mark());
}

std::string DescribeNode(const YAML::Node& node) {
  return DescribeShape(ShapeOf(node), node.IsScalar() ? node.Scalar() : "");
}

// The keys pass of the sweep section: known names, none twice (a --set overrides the file), and the fields of
// each parameter.
void CheckSweepKeys(const std::string& source, const std::vector<SweepItem>& items) {
  std::map<std::string, const SweepItem*> seen;
  for (const SweepItem& item : items) {
    if (std::find_if(std::begin(kSweepKeys), std::end(kSweepKeys),
                     [&](const char* name) { return item.name == name; }) == std::end(kSweepKeys))
      Fail(item.key_location, item.Key(), UnknownNameMessage("sweep", item.name, kSweepKeys));
    if (!item.key_location.from_set()) {
      const auto [it, inserted] = seen.emplace(item.name, &item);
      if (!inserted)
        Fail(item.key_location, item.Key(),
             fmt::format("set twice (first at {}); keep one", it->second->key_location.LineColumn()));
    }
    if (item.name != "parameters" || !item.value.IsSequence()) continue;
    for (std::size_t i = 0; i < item.value.size(); ++i) {
      const YAML::Node parameter = item.value[i];
      if (!parameter.IsMap()) continue;
      std::map<std::string, Location> fields;
      for (auto it = parameter.begin(); it != parameter.end(); ++it) {
        const Location where = NodeLocation(source, item, it->first, item.value_location);
        if (!it->first.IsScalar()) Fail(where, ParameterName(i), "a key must be a plain name, got a map or list");
        const std::string field = it->first.Scalar();
        const std::string key = ParameterName(i) + "." + field;
        if (std::find_if(std::begin(kSweepParameterFields), std::end(kSweepParameterFields),
                         [&](const char* name) { return field == name; }) == std::end(kSweepParameterFields))
          Fail(where, key, UnknownNameMessage(ParameterName(i), field, kSweepParameterFields));
        const auto [first, inserted] = fields.emplace(field, where);
        if (!inserted)
          Fail(where, key,
               where.from_set() ? std::string("set twice; keep one")
                                : fmt::format("set twice (first at {}); keep one", first->second.LineColumn()));
      }
    }
  }
}

// The value of a scalar read as a value of `spec`: types, then units, then (when `check_range`) the range.
// `key` names it in messages.
Entry SweepValueEntry(const KeySpec& spec, const std::string& key, const Location& where, const YAML::Node& node,
                      bool check_range) {
  Entry entry;
  entry.key = key;
  entry.key_location = where;
  entry.value_location = where;
  entry.shape = ShapeOf(node);
  if (entry.shape == Shape::kScalar) entry.text = node.Scalar();
  entry.spec = &spec;
  CheckModelType(entry);
  CheckUnit(entry);
  if (check_range) CheckRange(entry);
  return entry;
}

// a value of a model key in a sweep: a number, never 'derived'
double SweepModelValue(const KeySpec& spec, const Location& where, const YAML::Node& node) {
  const Entry entry = SweepValueEntry(spec, spec.key, where, node, /*check_range=*/true);
  if (!entry.value)
    Fail(where, spec.key, fmt::format("a sweep value must be a number; got '{}'", Trim(entry.text)));
  return *entry.value;
}

std::string WithSiUnit(const KeySpec& spec, double value) {
  std::string text = FormatNumber(value);
  if (!spec.SiUnit().empty()) text += " " + std::string(spec.SiUnit());
  return text;
}

// One parameter of the grid with where each of its values was written (for the cross-field messages).
struct ParsedSweepParameter {
  SweepParameter parameter;
  const KeySpec* spec = nullptr;
  std::vector<Location> locations;
};

struct SweepField {
  Location key_location;
  Location value_location;
  YAML::Node node;
};

ParsedSweepParameter ParseSweepParameter(const std::string& source, const SweepItem& item, std::size_t index,
                                         const std::vector<ParsedSweepParameter>& before) {
  const std::string name = ParameterName(index);
  const YAML::Node node = item.value[index];
  const Location where = NodeLocation(source, item, node, item.value_location);
  if (!node.IsMap())
    Fail(where, name,
         fmt::format("expected a map {{key: ..., values: [...]}} or {{key: ..., from: ..., to: ..., count: ...}}; "
                     "got {}",
                     DescribeNode(node)));
  std::map<std::string, SweepField> fields;
  for (auto it = node.begin(); it != node.end(); ++it) {
    SweepField field;
    field.key_location = NodeLocation(source, item, it->first, where);
    field.value_location = NodeLocation(source, item, it->second, field.key_location);
    field.node = it->second;
    fields.emplace(it->first.Scalar(), field);
  }
  auto field = [&](const char* field_name) -> const SweepField* {
    const auto it = fields.find(field_name);
    return it == fields.end() ? nullptr : &it->second;
  };

  // the key: a numeric model key, not varied twice
  const SweepField* key = field("key");
  if (!key)
    Fail(where, name,
         "key is missing: the model key to vary, e.g. {key: rotor.drop_speed, from: 1000 rpm, to: 8000 rpm, "
         "count: 15}");
  if (!key->node.IsScalar())
    Fail(key->value_location, name + ".key",
         fmt::format("expected a model key, e.g. rotor.drop_speed; got {}", DescribeNode(key->node)));
  const std::string model_key = key->node.Scalar();
  const KeySpec* spec = FindKey(model_key);
  if (!spec) {
    if (IsStudyKey(model_key) || model_key == "sweep" || model_key.rfind("sweep.", 0) == 0)
      Fail(key->value_location, name + ".key",
           fmt::format("'{}' is not a model key: a sweep varies the keys of the model sections (rotor, tdb, "
                       "contact, materials, thermal, environment, simulation)",
                       model_key));
    const std::string suggestion = SuggestKey(model_key);
    if (FindKey(suggestion))
      Fail(key->value_location, name + ".key",
           fmt::format("unknown model key '{}'; did you mean '{}'?", model_key, suggestion));
    Fail(key->value_location, name + ".key",
         fmt::format("unknown model key '{}' (`tdb init` writes every key with its meaning)", model_key));
  }
  if (spec->kind == ValueKind::kBool || spec->kind == ValueKind::kEnum)
    Fail(key->value_location, name + ".key",
         fmt::format("'{}' is not a numeric model key ({}): a sweep varies numbers", model_key,
                     spec->kind == ValueKind::kBool ? "it is true or false"
                                                    : "it is one of " + Join(spec->enum_names)));
  for (std::size_t j = 0; j < before.size(); ++j)
    if (before[j].parameter.key == model_key)
      Fail(key->value_location, name + ".key",
           fmt::format("'{}' is already varied by {}; a key varies once", model_key, ParameterName(j)));

  ParsedSweepParameter parsed;
  parsed.parameter.key = model_key;
  parsed.spec = spec;
  std::vector<double>& values = parsed.parameter.values;

  // a list of values
  const SweepField* list = field("values");
  const char* const range_fields[] = {"from", "to", "step", "count"};
  const SweepField* first_range = nullptr;
  const char* first_range_name = nullptr;
  for (const char* range_field : range_fields)
    if (!first_range && field(range_field)) first_range = field(range_field), first_range_name = range_field;
  if (list && first_range)
    Fail(first_range->key_location, name + "." + first_range_name,
         "give either values or a range (from, to and step or count), not both");
  if (list) {
    if (!list->node.IsSequence())
      Fail(list->value_location, name + ".values",
           fmt::format("expected a list of values, e.g. values: [1000 rpm, 2000 rpm]; got {}",
                       DescribeNode(list->node)));
    if (list->node.size() == 0)
      Fail(list->value_location, name + ".values", "expected at least one value; got an empty list");
    if (list->node.size() > kMaxSweepCases)
      Fail(list->value_location, name + ".values",
           fmt::format("has {} values; a sweep has at most {} cases", list->node.size(), kMaxSweepCases));
    for (std::size_t i = 0; i < list->node.size(); ++i) {
      const YAML::Node element = list->node[i];
      const Location at = NodeLocation(source, item, element, list->value_location);
      const double value = SweepModelValue(*spec, at, element);
      for (std::size_t j = 0; j < values.size(); ++j)
        if (values[j] == value)
          Fail(at, name + ".values",
               at.from_set() ? fmt::format("{} is listed twice; keep one", WithSiUnit(*spec, value))
                             : fmt::format("{} is listed twice (also at {}); keep one", WithSiUnit(*spec, value),
                                           parsed.locations[j].LineColumn()));
      values.push_back(value);
      parsed.locations.push_back(at);
    }
    return parsed;
  }

  // a range: from, to (both included) and step or count
  const SweepField* from = field("from");
  const SweepField* to = field("to");
  const SweepField* step = field("step");
  const SweepField* count = field("count");
  if (!first_range)
    Fail(where, name, "give the values, values: [...], or a range: from, to and step or count");
  if (!from) Fail(where, name, "a range needs from, to and one of step or count; from is missing");
  if (!to) Fail(where, name, "a range needs from, to and one of step or count; to is missing");
  if (step && count) Fail(count->key_location, name + ".count", "give either step or count, not both");
  if (!step && !count) Fail(where, name, "a range needs from, to and one of step or count; give step or count");
  const double low = SweepModelValue(*spec, from->value_location, from->node);
  const double high = SweepModelValue(*spec, to->value_location, to->node);
  if (!(low < high))
    Fail(from->value_location, name + ".from",
         fmt::format("must be less than to; got from '{}' = {} and to '{}' = {}", Trim(from->node.Scalar()),
                     WithSiUnit(*spec, low), Trim(to->node.Scalar()), WithSiUnit(*spec, high)));
  const SweepField* spacing = count ? count : step;
  std::size_t points = 0;
  if (count) {
    const std::string text = count->node.IsScalar() ? count->node.Scalar() : "";
    const std::optional<double> number = count->node.IsScalar() ? ParseNumber(text) : std::nullopt;
    if (!number || *number != std::floor(*number) || *number < 2)
      Fail(count->value_location, name + ".count",
           fmt::format("must be an integer >= 2 (the number of values from `from` to `to`, both included); got {}",
                       DescribeNode(count->node)));
    if (*number > static_cast<double>(kMaxSweepCases))
      Fail(count->value_location, name + ".count",
           fmt::format("must be at most {} (a sweep has at most {} cases); got {}", kMaxSweepCases, kMaxSweepCases,
                       text));
    points = static_cast<std::size_t>(*number);
    for (std::size_t i = 0; i + 1 < points; ++i)
      values.push_back(low + (high - low) * static_cast<double>(i) / static_cast<double>(points - 1));
    values.push_back(high);
  } else {
    const std::string step_key = name + ".step";
    const Entry entry = SweepValueEntry(*spec, step_key, step->value_location, step->node, /*check_range=*/false);
    if (entry.unit && entry.unit->offset != 0.0)
      Fail(step->value_location, step_key,
           fmt::format("a step is a difference: write it in {} (got '{}')", spec->SiUnit(), Trim(entry.text)));
    if (!entry.value)
      Fail(step->value_location, step_key, fmt::format("must be a number; got '{}'", Trim(entry.text)));
    const double delta = *entry.value;
    if (!(delta > 0))
      Fail(step->value_location, step_key,
           fmt::format("must be > 0, got {} (written as '{}')", WithSiUnit(*spec, delta), Trim(entry.text)));
    const double steps = (high - low) / delta;
    const double whole = std::round(steps);
    if (whole < 1 || std::abs(steps - whole) > 1e-9 * whole)
      Fail(step->value_location, step_key,
           fmt::format("'{}' does not divide to - from ({}): (to - from) / step = {}; choose a step that does, or "
                       "use count",
                       Trim(entry.text), WithSiUnit(*spec, high - low), FormatNumber(steps)));
    if (whole + 1 > static_cast<double>(kMaxSweepCases))
      Fail(step->value_location, step_key,
           fmt::format("gives {} values; a sweep has at most {} cases", FormatNumber(whole + 1), kMaxSweepCases));
    points = static_cast<std::size_t>(whole) + 1;
    for (std::size_t i = 0; i + 1 < points; ++i) values.push_back(low + delta * static_cast<double>(i));
    values.push_back(high);
  }
  if (spec->kind == ValueKind::kInteger)
    for (const double value : values)
      if (value != std::floor(value))
        Fail(spacing->value_location, name + (count ? ".count" : ".step"),
             fmt::format("gives the value {} for the integer key {}: choose one that gives whole numbers, or list "
                         "the values",
                         FormatNumber(value), model_key));
  for (std::size_t i = 0; i < values.size(); ++i)
    parsed.locations.push_back(i == 0                   ? from->value_location
                               : i + 1 == values.size() ? to->value_location
                                                        : spacing->value_location);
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
SweepDefinition ParseSweep(const std::string& source, const Collected& collected, const Location& kind_location,
                           const StudyParameters& base) {
  auto decisive = [&](const char* name) -> const SweepItem* {
    const SweepItem* found = nullptr;
    for (const SweepItem& item : collected.sweep_items)
      if (item.name == name) found = &item;
    return found;
  };
  const SweepItem* parameters = decisive("parameters");
  if (!parameters) {
    if (collected.sweep_section)
      Fail(*collected.sweep_section, "sweep.parameters",
           "is missing: a sweep varies one or two model keys, e.g. parameters: [{key: rotor.drop_speed, from: 1000 "
           "rpm, to: 8000 rpm, count: 15}]");
    Fail(kind_location, "study.kind",
         "a sweep needs a sweep section: the keys it varies, e.g. sweep: {parameters: [{key: rotor.drop_speed, "
         "from: 1000 rpm, to: 8000 rpm, count: 15}]}");
  }
  const YAML::Node& list = parameters->value;
  if (!list.IsSequence())
    Fail(parameters->value_location, "sweep.parameters",
         fmt::format("expected a list of one or two parameters, e.g. [{{key: rotor.drop_speed, values: [1000 rpm, "
                     "2000 rpm]}}]; got {}",
                     DescribeNode(list)));
  if (list.size() == 0)
    Fail(parameters->value_location, "sweep.parameters", "expected one or two parameters; got an empty list");
  if (list.size() > 2)
    Fail(NodeLocation(source, *parameters, list[2], parameters->value_location), ParameterName(2),
         fmt::format("at most two keys vary in a sweep (the grid is their product); got {}", list.size()));
  std::vector<ParsedSweepParameter> parsed;
  for (std::size_t i = 0; i < list.size(); ++i) parsed.push_back(ParseSweepParameter(source, *parameters, i, parsed));
  if (parsed.size() == 2 &&
      parsed[0].parameter.values.size() * parsed[1].parameter.values.size() > kMaxSweepCases)
    Fail(NodeLocation(source, *parameters, list[1], parameters->value_location), ParameterName(1),
         fmt::format("the grid has {} x {} = {} cases; a sweep has at most {}", parsed[0].parameter.values.size(),
                     parsed[1].parameter.values.size(),
                     parsed[0].parameter.values.size() * parsed[1].parameter.values.size(), kMaxSweepCases));

  SweepDefinition sweep;
  for (const ParsedSweepParameter& p : parsed) sweep.parameters.push_back(p.parameter);
  if (const SweepItem* item = decisive("limit_speed_tolerance")) {
    static const KeySpec spec = SweepSettingSpec("sweep.limit_speed_tolerance", ValueKind::kNumber, 0, true);
    sweep.limit_speed_tolerance = *SweepValueEntry(spec, spec.key, item->value_location, item->value, true).value;
  }
  std::optional<double> spectrum;
  if (const SweepItem* item = decisive("spectrum_max_frequency")) {
    static const KeySpec spec =
        SweepSettingSpec("sweep.spectrum_max_frequency", ValueKind::kDerivedNumber, 0, false);
    spectrum = SweepValueEntry(spec, spec.key, item->value_location, item->value, true).value;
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

Study Validate(const YAML::Node& root, const std::string& source, const std::string& default_name,
               const std::vector<std::string>& overrides) {
  // syntax of the overrides (the file's syntax was checked when it was parsed)
  std::vector<Entry> override_entries;
  for (const std::string& text : overrides) override_entries.push_back(ParseOverride(text));

  // keys
  Collected collected;
  if (root.IsMap()) {
    Flatten(root, "", source, &collected);
  } else if (!root.IsNull()) {
    Fail(At(source, root.Mark()), "study file",
         fmt::format("a study is a map of sections ({}, ...), got {}", "study, rotor, tdb, contact",
                     root.IsSequence() ? "a list" : "'" + root.Scalar() + "'"));
  }
  std::map<std::string, const Entry*> first_seen;
  for (const Entry& entry : collected.entries) {
    const auto [it, inserted] = first_seen.emplace(entry.key, &entry);
    if (!inserted)
      Fail(entry.key_location, entry.key,
           fmt::format("set twice (first at {}); keep one", it->second->key_location.LineColumn()));
  }
  for (Entry& entry : override_entries) {
    if (entry.key == "sweep") {
      std::vector<std::string> keys(std::begin(kSweepKeys), std::end(kSweepKeys));
      Fail(entry.key_location, entry.key,
           fmt::format("is a section, not a key; set one of its keys: {}", Join(keys)));
    }
    if (entry.key.rfind("sweep.", 0) == 0) {
      SweepItem item{entry.key.substr(std::string("sweep.").size()), entry.key_location, entry.value_location,
                     entry.node};
      if (!collected.sweep_section) collected.sweep_section = entry.key_location;
      collected.sweep_items.push_back(std::move(item));
      continue;
    }
    CheckOverrideKey(entry);
    collected.entries.push_back(std::move(entry));
  }
  CheckSweepKeys(source, collected.sweep_items);
  for (Entry& entry : collected.entries) entry.spec = FindKey(entry.key);

  // types: the kind first, as it decides what the rest of the file means
  for (const Entry& entry : collected.entries)
    if (entry.key == "study.kind") CheckStudyType(entry);
  Study study;
  Location kind_location;
  kind_location.source = source;
  if (const Entry* kind_entry = Decisive(collected, "study.kind")) {
    const KindInfo* kind = FindKind(kind_entry->text);
    if (kind->arrives_with[0] != '\0')
      Fail(kind_entry->value_location, "study.kind",
           fmt::format("'{}' is not available in this version of tdb (it arrives with {})", kind->name,
                       kind->arrives_with));
    study.kind = kind->kind;
    kind_location = kind_entry->value_location;
  }
  if (study.kind != StudyKind::kSweep && collected.sweep_section)
    Fail(*collected.sweep_section, "sweep",
         fmt::format("the sweep section is for study.kind 'sweep', and this study is of kind '{}' (set "
                     "study.kind: sweep, or remove the section)",
                     StudyKindName(study.kind)));
  if (study.kind != StudyKind::kOptimize && collected.optimize_section)
    Fail(*collected.optimize_section, "optimize",
         fmt::format("the optimize section is for study.kind 'optimize', and this study is of kind '{}'",
                     StudyKindName(study.kind)));
  if (study.kind == StudyKind::kOptimize && !collected.optimize_section)
    Fail(kind_location, "optimize", "a study of kind optimize needs an optimize section (`tdb init --kind optimize`)");
  if (study.kind != StudyKind::kCalibrate && collected.calibrate_section)
    Fail(*collected.calibrate_section, "calibrate",
         fmt::format("the calibrate section is for study.kind 'calibrate', and this study is of kind '{}'",
                     StudyKindName(study.kind)));
  if (study.kind == StudyKind::kCalibrate && !collected.calibrate_section)
    Fail(kind_location, "calibrate",
         "a study of kind calibrate needs a calibrate section (`tdb init --kind calibrate`)");
  for (const KindSection& section : collected.kind_sections)
    Fail(section.location, section.key,
         fmt::format("the {0} section is for study.kind '{0}', which is not available in this version of tdb (it "
                     "arrives with {1})",
                     section.kind->name, section.kind->arrives_with));
  for (Entry& entry : collected.entries) {
    if (entry.is_section)
      Fail(entry.value_location, entry.key,
           fmt::format("is a section: expected its keys beneath it ({}), got {}", ChildrenOf(entry.key),
                       DescribeShape(entry.shape, entry.text)));
    if (entry.spec) {
      CheckModelType(entry);
    } else {
      CheckStudyType(entry);
    }
  }

  // units
  for (Entry& entry : collected.entries)
    if (entry.spec) CheckUnit(entry);

  // ranges
  for (const Entry& entry : collected.entries) {
    if (entry.spec) {
      CheckRange(entry);
    } else if (entry.key == "study.name") {
      CheckStudyName(entry);
    }
  }

  // the typed structs
  study.name = default_name;
  for (const Entry& entry : collected.entries) {
    if (entry.spec) {
      entry.spec->set(study.parameters, entry.value);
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
    name.value_location.source = source;
    CheckStudyName(name);
  }

  // cross-field rules
  CheckStiffnessUnits(collected, study.parameters);
  if (auto problem = FindProblem(study.parameters.model)) FailProblem(collected, source, *problem);
  if (auto problem = FindProblem(study.parameters.options)) FailProblem(collected, source, *problem);

  // the sweep section (its values are values of model keys; each case is checked as a study of its own)
  if (study.kind == StudyKind::kSweep) study.sweep = ParseSweep(source, collected, kind_location, study.parameters);
  if (study.kind == StudyKind::kOptimize)
    study.optimize = ParseOptimizeSection(collected.optimize_node, source, collected.optimize_section->line,
                                          collected.optimize_section->column, study.parameters);
  if (study.kind == StudyKind::kCalibrate)
    study.calibrate = ParseCalibrateSection(collected.calibrate_node, source, collected.calibrate_section->line,
                                            collected.calibrate_section->column, study.parameters);
  return study;
}

}  // namespace

std::string SuggestKey(std::string_view unknown_key) {
  std::vector<std::string> candidates(std::begin(kStudyKeys), std::end(kStudyKeys));
  for (const KeySpec& spec : ModelKeys()) candidates.push_back(spec.key);
  for (const std::string& group : Groups()) candidates.push_back(group);
  for (const KindInfo& info : kKinds)
    if (info.kind != StudyKind::kSimulate) candidates.push_back(info.name);
  for (const char* key : kSweepKeys) candidates.push_back(std::string("sweep.") + key);

  const std::string_view last = LastComponent(unknown_key);
  const std::string_view parent = Parent(unknown_key);
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& candidate : candidates) {
    if (candidate == unknown_key) continue;
    // over the full dotted key: catches a misspelt section as well ("tbd.width")
    std::size_t distance = EditDistance(unknown_key, candidate);
    std::size_t tolerance = Tolerance(unknown_key.size());
    if (Parent(candidate) == parent) {
      // over the last component among the keys of the same section
      const std::size_t local = EditDistance(last, LastComponent(candidate));
      if (local <= Tolerance(last.size()) && local < distance) distance = local, tolerance = Tolerance(last.size());
    } else if (last.size() >= 3 && LastComponent(candidate) == last && distance > 1) {
      // the right name in the wrong section ("tdb.friction" -> "contact.friction")
      distance = 2;
      tolerance = 2;
    }
    if (distance <= tolerance && distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

Study LoadStudyText(std::string_view text, const std::string& source, const std::string& default_name,
                    const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& error) {
    throw InputError(fmt::format("{}: YAML syntax error: {}", At(source, error.mark).Prefix(), error.msg));
  }
  try {
    return Validate(root, source, default_name, overrides);
  } catch (const YAML::Exception& error) {
    // yaml-cpp may still complain while the tree is walked (e.g. an alias it cannot follow)
    throw InputError(fmt::format("{}: YAML error: {}", At(source, error.mark).Prefix(), error.msg));
  }
}

Study LoadStudyFile(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) throw InputError(path + ": cannot open: Is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read: " + std::strerror(errno));
  return LoadStudyText(text.str(), path, std::filesystem::path(path).stem().string(), overrides);
}

Study LoadEmbeddedDefaultStudy(const std::vector<std::string>& overrides) {
  return LoadStudyText(EmbeddedDefaultStudyText(), kEmbeddedStudySource, EmbeddedDefaultStudyName(), overrides);
}

}  // namespace tdb::cli
