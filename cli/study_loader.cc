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

#include "cli/embedded_study.h"
#include "cli/units.h"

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
    {StudyKind::kSweep, "sweep", "the sweep issue"},
    {StudyKind::kOptimize, "optimize", "the optimization issue"},
    {StudyKind::kCalibrate, "calibrate", "the calibration issue"},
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

// All that the passes collect from the file and the overrides.
struct Collected {
  std::vector<Entry> entries;  // file entries in document order, then --set entries in command-line order
  std::map<std::string, Location> sections;  // where each section of the file starts
  std::vector<KindSection> kind_sections;
};

void Flatten(const YAML::Node& map, const std::string& prefix, const std::string& source, Collected* out) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const Location key_location = At(source, it->first.Mark());
    if (!it->first.IsScalar())
      Fail(key_location, prefix.empty() ? "study file" : prefix, "a key must be a plain name, got a map or list");
    const std::string name = it->first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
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
  return entry;
}

void CheckOverrideKey(const Entry& entry) {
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
    CheckOverrideKey(entry);
    collected.entries.push_back(std::move(entry));
  }
  for (Entry& entry : collected.entries) entry.spec = FindKey(entry.key);

  // types: the kind first, as it decides what the rest of the file means
  for (const Entry& entry : collected.entries)
    if (entry.key == "study.kind") CheckStudyType(entry);
  Study study;
  if (const Entry* kind_entry = Decisive(collected, "study.kind")) {
    const KindInfo* kind = FindKind(kind_entry->text);
    if (kind->kind != StudyKind::kSimulate)
      Fail(kind_entry->value_location, "study.kind",
           fmt::format("'{}' is not available in this version of tdb (it arrives with {})", kind->name,
                       kind->arrives_with));
    study.kind = kind->kind;
  }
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
  return study;
}

}  // namespace

const char* StudyKindName(StudyKind kind) {
  for (const KindInfo& info : kKinds)
    if (info.kind == kind) return info.name;
  return "?";
}

std::optional<StudyKind> ParseStudyKind(std::string_view name) {
  if (const KindInfo* info = FindKind(name)) return info->kind;
  return std::nullopt;
}

const char* StudyKindArrivesWith(StudyKind kind) {
  for (const KindInfo& info : kKinds)
    if (info.kind == kind) return info.arrives_with;
  return "";
}

std::string SuggestKey(std::string_view unknown_key) {
  std::vector<std::string> candidates(std::begin(kStudyKeys), std::end(kStudyKeys));
  for (const KeySpec& spec : ModelKeys()) candidates.push_back(spec.key);
  for (const std::string& group : Groups()) candidates.push_back(group);
  for (const KindInfo& info : kKinds)
    if (info.kind != StudyKind::kSimulate) candidates.push_back(info.name);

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
