#include "cli/yaml_reader.h"

#include "cli/text_input.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace tdb::cli {

using namespace ::tdb::study;  // the key registry and the units, throughout this file

// ---- where

std::string Location::Prefix() const {
  return from_set() ? "--set " + set_text : fmt::format("{}:{}:{}", source, line, column);
}

std::string Location::LineColumn() const { return fmt::format("{}:{}", line, column); }

Location SetLocation(const std::string& source, const std::string& set_text) {
  Location location;
  location.source = source;
  location.set_text = set_text;
  return location;
}

Location MarkLocation(const std::string& source, const YAML::Mark& mark) {
  Location location;
  location.source = source;
  // yaml-cpp marks are 0-based; a node without a position has -1
  if (mark.line >= 0) {
    location.line = mark.line + 1;
    location.column = mark.column + 1;
  }
  return location;
}

void Fail(const Location& where, std::string_view key, std::string_view message) {
  throw InputError(fmt::format("{}: {}: {}", where.Prefix(), key, message));
}

// ---- the tree

const YamlNode* YamlNode::Find(std::string_view entry_name) const {
  if (!IsMap()) return nullptr;
  for (const YamlNode& child : children)
    if (child.name == entry_name) return &child;
  return nullptr;
}

const YamlNode& YamlNode::Get(std::string_view entry_name) const {
  if (const YamlNode* child = Find(entry_name)) return *child;
  throw std::logic_error(fmt::format("{}: no entry '{}' (the caller checks the keys first)", key, entry_name));
}

void YamlNode::Fail(std::string_view message) const { ::tdb::cli::Fail(where, key, message); }

namespace {

// a real study has a few hundred nodes (a sweep's list of values up to 10000); beyond this the document is
// aliases expanding into each other
constexpr std::size_t kMaxNodes = 200000;
constexpr int kMaxDepth = 100;

// Whether the quoted scalar that starts at text[start] (a " or a ') is closed before the end of the text:
// in double quotes a backslash escapes the next character (\"), in single quotes a quote is doubled ('').
bool QuoteIsClosed(std::string_view text, std::size_t start) {
  const char quote = text[start];
  for (std::size_t i = start + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;
      } else {
        return true;
      }
    }
  }
  return false;
}

struct TreeBuilder {
  std::string source;
  const Location* set = nullptr;  // a --set value: every node is at the override
  std::size_t count = 0;
  std::string_view text;  // the document as parsed (empty: not known)

  // yaml-cpp reads a quoted scalar that is never closed to the end of the document: every later key would
  // vanish into it. Refused at the opening quote.
  void CheckQuote(const YAML::Node& scalar, const Location& where, std::string_view key) const {
    if (text.empty() || set) return;
    const YAML::Mark mark = scalar.Mark();
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text.size()) return;
    auto start = static_cast<std::size_t>(mark.pos);
    // the mark may be at the node's properties, an anchor (&name) or a tag (!!str), before the quote
    while (start < text.size() && (text[start] == '&' || text[start] == '!')) {
      while (start < text.size() && text[start] != ' ' && text[start] != '\t' && text[start] != '\n') ++start;
      while (start < text.size() && (text[start] == ' ' || text[start] == '\t')) ++start;
    }
    if (start >= text.size() || (text[start] != '"' && text[start] != '\'')) return;
    if (QuoteIsClosed(text, start)) return;
    Location at_quote = where;
    at_quote.column += static_cast<int>(start - static_cast<std::size_t>(mark.pos));  // properties are on its line
    ::tdb::cli::Fail(at_quote, key.empty() ? "study file" : key,
                     fmt::format("the quoted value is not closed: no closing {0} before the end of the file (the "
                                 "rest of the file would be part of the value); close it with {0}",
                                 text[start]));
  }

  Location At(const YAML::Mark& mark, const Location& fallback) const {
    if (set) return *set;
    return mark.line < 0 ? fallback : MarkLocation(source, mark);
  }

  // `out` has its name, key and key_where; `fallback` is where an empty value is
  void Build(const YAML::Node& yaml, YamlNode& out, const Location& fallback, int depth) {
    out.where = !yaml.IsDefined() || yaml.IsNull() ? (set ? *set : fallback) : At(yaml.Mark(), fallback);
    if (depth > kMaxDepth) {
      // named by the outermost key (the path to here repeats itself)
      const std::string outer = out.key.substr(0, out.key.find_first_of(".["));
      ::tdb::cli::Fail(out.where, outer.empty() ? "study file" : outer,
                       fmt::format("is nested more than {} levels deep (an alias that contains itself?)", kMaxDepth));
    }
    if (++count > kMaxNodes)
      ::tdb::cli::Fail(out.where, out.key.empty() ? "study file" : out.key,
                       fmt::format("the document has more than {} values (aliases that expand into each other?)",
                                   kMaxNodes));
    if (yaml.IsScalar()) {
      CheckQuote(yaml, out.where, out.key);
      out.type = YamlNode::Type::kScalar;
      out.text = yaml.Scalar();
      // yaml-cpp writes some escapes of a double-quoted string (\_ \N \L \P) as single Latin-1 bytes: the text
      // would not be UTF-8, and the effective study that writes it back would be refused (fuzz finding)
      if (FindInvalidUtf8(out.text) != std::string::npos)
        ::tdb::cli::Fail(out.where, out.key.empty() ? "study file" : out.key,
                         "an escape sequence of this quoted string gives a character that is not UTF-8 text "
                         "(\\_, \\N, \\L or \\P): write the character itself");
    } else if (yaml.IsMap()) {
      out.type = YamlNode::Type::kMap;
      for (auto it = yaml.begin(); it != yaml.end(); ++it) {
        const Location key_where = At(it->first.Mark(), out.where);
        if (!it->first.IsScalar())
          ::tdb::cli::Fail(key_where, out.key.empty() ? "study file" : out.key,
                           "a key must be a plain name, got a map or list");
        YamlNode child;
        child.name = it->first.Scalar();
        child.key = out.key.empty() ? child.name : out.key + "." + child.name;
        child.key_where = key_where;
        CheckQuote(it->first, key_where, child.key);
        Build(it->second, child, key_where, depth + 1);
        out.children.push_back(std::move(child));
      }
    } else if (yaml.IsSequence()) {
      out.type = YamlNode::Type::kSequence;
      for (std::size_t i = 0; i < yaml.size(); ++i) {
        YamlNode child;
        child.key = fmt::format("{}[{}]", out.key, i);
        Build(yaml[i], child, out.where, depth + 1);
        child.key_where = child.where;
        out.children.push_back(std::move(child));
      }
    } else {
      out.type = YamlNode::Type::kNull;
    }
  }
};

}  // namespace

YamlNode ReadYamlTree(const YAML::Node& root, const std::string& source, std::string_view text) {
  TreeBuilder builder{source, nullptr, 0, text};
  YamlNode tree;
  Location top;
  top.source = source;
  tree.key_where = top;
  builder.Build(root, tree, top, 0);
  tree.key_where = tree.where;
  return tree;
}

YamlNode ReadSetValue(const YAML::Node& value, const std::string& key, const Location& where) {
  TreeBuilder builder{where.source, &where, 0, {}};
  YamlNode tree;
  tree.key = key;
  tree.key_where = where;
  builder.Build(value, tree, where, 0);
  return tree;
}

std::string Describe(YamlNode::Type type, const std::string& text) {
  switch (type) {
    case YamlNode::Type::kScalar: return fmt::format("'{}'", text);
    case YamlNode::Type::kNull: return "nothing";
    case YamlNode::Type::kMap: return "a map";
    case YamlNode::Type::kSequence: return "a list";
  }
  return "?";
}

std::string Describe(const YamlNode& node) { return Describe(node.type, node.text); }

// ---- --set on the tree

std::vector<KeyStep> SplitKey(const std::string& key, const Location& where) {
  auto bad = [&]() {
    Fail(where, key,
         "cannot read the key: write names joined by '.' and list items as [N], e.g. sweep.parameters[0].count");
  };
  std::vector<KeyStep> steps;
  std::size_t i = 0;
  while (i < key.size()) {
    const std::size_t end = std::min(key.find_first_of(".[]", i), key.size());
    if (end == i) bad();
    steps.push_back({key.substr(i, end - i), 0});
    i = end;
    while (i < key.size() && key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos) bad();
      const std::string digits = key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        bad();
      steps.push_back({"", static_cast<std::size_t>(std::stoul(digits))});
      i = close + 1;
    }
    if (i == key.size()) break;
    if (key[i] != '.' || i + 1 == key.size()) bad();
    ++i;
  }
  if (steps.empty()) bad();
  return steps;
}

std::string JoinKey(const std::string& base, const std::vector<KeyStep>& steps) {
  std::string key = base;
  for (const KeyStep& step : steps) {
    if (step.is_index()) {
      key += fmt::format("[{}]", step.index);
    } else {
      key += (key.empty() ? "" : ".") + step.name;
    }
  }
  return key;
}

namespace {

// gives `node` and its descendants the keys of its place
void Rekey(YamlNode& node, const std::string& key) {
  node.key = key;
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    YamlNode& child = node.children[i];
    Rekey(child, node.IsMap() ? (key.empty() ? child.name : key + "." + child.name) : fmt::format("{}[{}]", key, i));
  }
}

std::string Items(std::size_t count) {
  if (count == 1) return "1 item, [0]";
  return fmt::format("{} items, [0] to [{}]", count, count - 1);
}

}  // namespace

void ApplyOverride(YamlNode& node, const std::vector<KeyStep>& steps, const YamlNode& value, const Location& where) {
  YamlNode* at = &node;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const KeyStep& step = steps[s];
    if (step.is_index()) {
      const std::string item = fmt::format("{}[{}]", at->key, step.index);
      if (at->IsNull()) Fail(where, item, fmt::format("no such item: {} is not set", at->key));
      if (!at->IsSequence())
        Fail(where, item, fmt::format("{} is {}, not a list: it has no item [{}]", at->key, Describe(*at), step.index));
      if (step.index >= at->size())
        Fail(where, item, fmt::format("no such item: {} has {}", at->key, Items(at->size())));
      at = &at->children[step.index];
      continue;
    }
    const std::string entry = at->key.empty() ? step.name : at->key + "." + step.name;
    if (at->IsNull()) at->type = YamlNode::Type::kMap;  // an empty value becomes a map of what is set
    if (at->IsSequence())
      Fail(where, entry,
           fmt::format("{} is a list: give the index of an item, e.g. {}[0].{}", at->key, at->key, step.name));
    if (at->IsScalar())
      Fail(where, entry, fmt::format("{} is {}, not a map: it has no key '{}'", at->key, Describe(*at), step.name));
    // the entry that counts is the last one written; a dotted name (`rotor.drop_speed: ...` in a `set:` map)
    // is matched as a whole, the longest first
    YamlNode* found = nullptr;
    std::size_t end = s + 1;
    while (end < steps.size() && !steps[end].is_index()) ++end;
    for (std::size_t last = end; last > s && !found; --last) {
      std::string dotted = steps[s].name;
      for (std::size_t k = s + 1; k < last; ++k) dotted += "." + steps[k].name;
      for (YamlNode& child : at->children)
        if (child.name == dotted) found = &child;
      if (found) s = last - 1;
    }
    if (!found && s + 1 < steps.size() && steps[s + 1].is_index()) {
      // an item of a list the section does not have: most likely a misspelt list
      std::vector<std::string> names;
      for (const YamlNode& child : at->children) names.push_back(child.name);
      const std::string closest = ClosestName(step.name, names);
      Fail(where, entry,
           closest.empty() ? fmt::format("no such list: {} is not set", entry)
                           : fmt::format("no such list; did you mean '{}'?", at->key.empty() ? closest : at->key + "." + closest));
    }
    if (!found) {
      YamlNode child;
      child.name = step.name;
      child.key = entry;
      child.where = where;
      child.key_where = where;
      at->children.push_back(std::move(child));
      found = &at->children.back();
    }
    at = found;
  }
  const std::string key = at->key;
  at->type = value.type;
  at->text = value.text;
  at->children = value.children;
  at->where = where;
  Rekey(*at, key);
}

// ---- names

std::string Join(const std::vector<std::string>& items, std::string_view separator) {
  std::string joined;
  for (const std::string& item : items) {
    if (!joined.empty()) joined += separator;
    joined += item;
  }
  return joined;
}

std::string Trim(std::string_view text) {
  auto is_space = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return std::string(text);
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  return EditDistance(a, b, std::max(a.size(), b.size()));
}

std::size_t EditDistance(std::string_view a, std::string_view b, std::size_t bound) {
  // the distance is at least the difference of the lengths
  if ((a.size() > b.size() ? a.size() - b.size() : b.size() - a.size()) > bound) return bound + 1;
  bound = std::min(bound, std::max(a.size(), b.size()));  // no distance is larger
  // d(i, j) over the band |i - j| <= bound only (a cell outside it is more than `bound`), three rows at a time:
  // d(i, j) is rows[i % 3][j + bound - i]
  const std::size_t beyond = bound + 1;
  std::vector<std::size_t> rows[3];
  for (std::vector<std::size_t>& row : rows) row.assign(2 * bound + 1, beyond);
  auto d = [&](std::size_t i, std::size_t j) {
    return (i > j ? i - j : j - i) > bound ? beyond : std::min(rows[i % 3][j + bound - i], beyond);
  };
  for (std::size_t j = 0; j <= std::min(b.size(), bound); ++j) rows[0][j + bound] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::vector<std::size_t>& row = rows[i % 3];
    const std::size_t first = i > bound ? i - bound : 0;
    const std::size_t last = std::min(b.size(), i + bound);
    for (std::size_t j = first; j <= last; ++j) {
      std::size_t value = i;  // d(i, 0)
      if (j > 0) {
        const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
        value = std::min({d(i - 1, j) + 1, d(i, j - 1) + 1, d(i - 1, j - 1) + cost});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) value = std::min(value, d(i - 2, j - 2) + 1);
      }
      row[j + bound - i] = value;
    }
  }
  return d(a.size(), b.size());
}

std::size_t Tolerance(std::size_t length) { return std::clamp<std::size_t>(length / 4, 1, kMaxTolerance); }

std::string_view LastComponent(std::string_view key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}

std::string_view Parent(std::string_view key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string_view() : key.substr(0, dot);
}

std::string SuggestDottedKey(std::string_view unknown_key, const std::vector<std::string>& candidates) {
  const std::string_view last = LastComponent(unknown_key);
  const std::string_view parent = Parent(unknown_key);
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& candidate : candidates) {
    if (candidate == unknown_key) continue;
    // over the full dotted key: catches a misspelt section as well ("tbd.width")
    std::size_t distance = EditDistance(unknown_key, candidate, kMaxTolerance);
    std::size_t tolerance = Tolerance(unknown_key.size());
    if (Parent(candidate) == parent) {
      // over the last component among the keys of the same section
      const std::size_t local = EditDistance(last, LastComponent(candidate), kMaxTolerance);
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

std::string ClosestName(std::string_view name, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const std::string& candidate : names) {
    const std::size_t distance = EditDistance(name, candidate, Tolerance(candidate.size()));
    if (distance <= Tolerance(candidate.size()) && distance < best_distance) best = candidate, best_distance = distance;
  }
  return best;
}

std::string UnknownKeyMessage(std::string_view section, std::string_view name,
                              const std::vector<std::string>& allowed) {
  const std::string best = ClosestName(name, allowed);
  if (!best.empty()) return fmt::format("unknown key; did you mean '{}.{}'?", section, best);
  return fmt::format("unknown key; the keys of '{}' are: {}", section, Join(allowed));
}

// ---- the checks

namespace {

void CheckEntries(const YamlNode& map, const std::vector<std::string>& allowed,
                  const std::vector<std::string>& required) {
  for (std::size_t i = 0; i < map.size(); ++i) {
    const YamlNode& entry = map[i];
    if (std::find(allowed.begin(), allowed.end(), entry.name) == allowed.end())
      Fail(entry.key_where, entry.key, UnknownKeyMessage(map.key, entry.name, allowed));
    for (std::size_t j = 0; j < i; ++j)
      if (map[j].name == entry.name)
        Fail(entry.key_where, entry.key,
             map[j].key_where.from_set()
                 ? std::string("set twice; keep one")
                 : fmt::format("set twice (first at {}); keep one", map[j].key_where.LineColumn()));
  }
  for (const std::string& name : required)
    if (!map.Find(name))
      Fail(map.where, map.key + "." + name, fmt::format("is missing ({} needs: {})", map.key, Join(required)));
}

}  // namespace

void CheckKeys(const YamlNode& map, const std::vector<std::string>& allowed,
               const std::vector<std::string>& required) {
  if (!map.IsMap()) map.Fail(fmt::format("expected a map ({}), got {}", Join(allowed), Describe(map)));
  CheckEntries(map, allowed, required);
}

void CheckSection(const YamlNode& section, const std::vector<std::string>& allowed,
                  const std::vector<std::string>& required) {
  if (!section.IsMap())
    section.Fail(fmt::format("is a section: expected its keys beneath it ({}), got {}", Join(allowed),
                             Describe(section)));
  CheckEntries(section, allowed, required);
}

YamlNode KeyOf(const YamlNode& entry) {
  YamlNode key;
  key.type = YamlNode::Type::kScalar;
  key.text = entry.name;
  key.key = entry.key;
  key.where = key.key_where = entry.key_where;
  return key;
}

namespace {

void AddModelKeyEntries(const YamlNode& map, const std::string& prefix, std::vector<YamlNode>* out) {
  for (const YamlNode& child : map.children) {
    const std::string name = prefix + child.name;
    if (child.IsMap() && !FindKey(name)) {
      AddModelKeyEntries(child, name + ".", out);
      continue;
    }
    YamlNode entry = child;
    entry.name = name;
    out->push_back(std::move(entry));
  }
}

}  // namespace

std::vector<YamlNode> ModelKeyEntries(const YamlNode& map) {
  std::vector<YamlNode> entries;
  AddModelKeyEntries(map, "", &entries);
  return entries;
}

std::string Text(const YamlNode& node) {
  if (!node.IsScalar()) node.Fail(fmt::format("expected a string; got {}", Describe(node)));
  return node.text;
}

namespace {

std::string Lower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

}  // namespace

std::optional<bool> ParseBool(std::string_view text) {
  // YAML 1.1 booleans, as yaml-cpp reads them
  const std::string lower = Lower(text);
  if (lower == "true" || lower == "yes" || lower == "on") return true;
  if (lower == "false" || lower == "no" || lower == "off") return false;
  return std::nullopt;
}

bool Bool(const YamlNode& node) {
  const std::optional<bool> value = node.IsScalar() ? ParseBool(node.text) : std::nullopt;
  if (!value) node.Fail(fmt::format("expected true or false, got {}", Describe(node)));
  return *value;
}

std::string NotOneOfMessage(std::string_view text, const std::vector<std::string>& names) {
  std::string hint;
  for (const std::string& name : names)
    if (EditDistance(text, name, Tolerance(name.size())) <= Tolerance(name.size())) hint = fmt::format("; did you mean '{}'?", name);
  return fmt::format("must be one of {}; got '{}'{}", Join(names), text, hint);
}

std::string OneOf(const YamlNode& node, const std::vector<std::string>& names) {
  if (!node.IsScalar()) node.Fail(fmt::format("expected one of {}; got {}", Join(names), Describe(node)));
  if (std::find(names.begin(), names.end(), node.text) == names.end()) node.Fail(NotOneOfMessage(node.text, names));
  return node.text;
}

long Integer(const YamlNode& node, long low, long high) {
  const std::optional<double> value = node.IsScalar() ? ParseNumber(node.text) : std::nullopt;
  if (!value || *value != std::floor(*value) || *value < static_cast<double>(low) ||
      *value > static_cast<double>(high))
    node.Fail(high == kNoIntegerLimit
                  ? fmt::format("expected an integer >= {}, got {}", low, Describe(node))
                  : fmt::format("expected an integer in [{}, {}], got {}", low, high, Describe(node)));
  return static_cast<long>(*value);
}

namespace {

// a key spec for a value that is not a model key's
KeySpec QuantitySpec(const std::string& key, Dimension dimension, const Range& range) {
  KeySpec spec;
  spec.key = key;
  spec.kind = ValueKind::kNumber;
  spec.dimension = dimension;
  spec.range = range;
  return spec;
}

}  // namespace

double Quantity(const YamlNode& node, std::optional<Dimension> dimension, const Range& range) {
  if (dimension) {
    const KeySpec spec = QuantitySpec(node.key, *dimension, range);
    return *ReadKeyValue(spec, node.key, node, /*check_range=*/true).value;
  }
  // a metric's value: a bare number is in the metric's (SI) unit, any known unit converts to SI
  const char* expected = "a number (in SI) or a string '<number> <unit>'";
  if (!node.IsScalar()) node.Fail(fmt::format("expected {}; got {}", expected, Describe(node)));
  if (ParseBool(node.text)) node.Fail(fmt::format("expected {}; got the boolean '{}'", expected, node.text));
  const std::optional<NumberWithUnit> number = SplitNumberAndUnit(node.text);
  if (!number) node.Fail(fmt::format("expected {}; got '{}'", expected, node.text));
  double value = number->number;
  if (!number->unit.empty()) {
    const Unit* unit = FindUnit(number->unit);
    if (!unit)
      node.Fail(fmt::format("unknown unit '{}'; write a bare number in SI, or a unit of the README's list",
                            number->unit));
    const std::optional<double> si = ToSi(*unit, number->number_text);
    if (!si) node.Fail(fmt::format("'{}' is beyond the range of a number", Trim(node.text)));
    value = *si;
  }
  if (!range.Contains(value))
    node.Fail(fmt::format("must be {}, got {}", range.Describe(""), FormatNumber(value)));
  return value;
}

double Difference(const YamlNode& node, Dimension dimension) {
  const KeySpec spec = QuantitySpec(node.key, dimension, Range{});
  const KeyReading reading = ReadKeyValue(spec, node.key, node, /*check_range=*/false);
  if (reading.unit && reading.unit->offset != 0.0)
    node.Fail(fmt::format("is a difference: write it in {} (got '{}')", spec.SiUnit(), Trim(reading.text)));
  return *reading.value;
}

const KeySpec& NumericModelKey(const YamlNode& node, const ModelKeyUse& use) {
  const std::string name = Text(node);
  const KeySpec* spec = FindKey(name);
  if (!spec && study::FindTableKey(name))
    node.Fail(fmt::format("'{}' is not a numeric model key (it is a table of rows){}", name,
                          use.why.empty() ? "" : ": " + use.why));
  if (!spec) {
    const std::string top = name.substr(0, name.find('.'));
    if (top == "study" || top == "sweep" || top == "optimize" || top == "calibrate")
      node.Fail(fmt::format("'{}' is not a model key: the model keys are those of the sections rotor, tdb, "
                            "contact, materials, thermal, gaps, environment{}",
                            name, use.simulation ? ", simulation" : ""));
    std::vector<std::string> model_keys;
    for (const KeySpec& key : ModelKeys()) model_keys.push_back(key.key);
    const std::string suggestion = SuggestDottedKey(name, model_keys);
    if (!suggestion.empty()) node.Fail(fmt::format("unknown model key '{}'; did you mean '{}'?", name, suggestion));
    node.Fail(fmt::format("unknown model key '{}' (`tdb init` writes every key with its meaning)", name));
  }
  std::string not_numeric;
  if (spec->kind == ValueKind::kBool) not_numeric = "it is true or false";
  if (spec->kind == ValueKind::kEnum) not_numeric = "it is one of " + Join(spec->enum_names);
  if (spec->kind == ValueKind::kInteger && !use.integers) not_numeric = "it is an integer";
  if (!not_numeric.empty())
    node.Fail(fmt::format("'{}' is not a numeric model key ({}){}", name, not_numeric,
                          use.why.empty() ? "" : ": " + use.why));
  if (!use.simulation && name.rfind("simulation.", 0) == 0)
    node.Fail(fmt::format("'{}' is a simulation setting, not a model parameter", name));
  return *spec;
}

double ModelValue(const KeySpec& spec, const YamlNode& node, const std::string& key) {
  const std::string& name = key.empty() ? node.key : key;
  const KeyReading reading = ReadKeyValue(spec, name, node, /*check_range=*/true);
  if (!reading.value) Fail(node.where, name, fmt::format("must be a number; got '{}'", Trim(reading.text)));
  if (const std::optional<std::string> warning = BareNumberWarning(reading)) ReadingWarnings::Add(*warning);
  return *reading.value;
}

// ---- warnings while a study is read

namespace {
thread_local ReadingWarnings* innermost_warnings = nullptr;
}  // namespace

ReadingWarnings::ReadingWarnings() : outer_(innermost_warnings) { innermost_warnings = this; }

ReadingWarnings::~ReadingWarnings() { innermost_warnings = outer_; }

void ReadingWarnings::Add(const std::string& warning) {
  if (!innermost_warnings) return;
  std::vector<std::string>& warnings = innermost_warnings->warnings_;
  // a value read twice (a --set and the file's section both walked) is one warning
  if (std::find(warnings.begin(), warnings.end(), warning) == warnings.end()) warnings.push_back(warning);
}

namespace {

// the unit a bare number was likely meant in (study::LikelyMeantUnit), or nullptr
const Unit* MeantUnit(const KeyReading& reading) {
  if (!reading.spec || !reading.number || reading.unit || !reading.value) return nullptr;
  return study::LikelyMeantUnit(*reading.spec, *reading.value);
}

}  // namespace

std::string BareNumberHint(const KeyReading& reading) {
  const Unit* meant = MeantUnit(reading);
  if (!meant) return "";
  return fmt::format(" (a bare number is SI; write \"{} {}\" if that is what you mean)", reading.number->number_text,
                     meant->name);
}

std::optional<std::string> BareNumberWarning(const KeyReading& reading) {
  const Unit* meant = MeantUnit(reading);
  if (!meant) return std::nullopt;
  const KeySpec& spec = *reading.spec;
  const std::string& written = reading.number->number_text;
  std::string read_as = WithSiUnit(spec, *reading.value);
  // the SI value in the unit a person reads it in, where that is not SI (a mass is read in kg)
  const std::string engineering = study::InEngineeringUnit(spec.dimension, *reading.value);
  if (!engineering.empty()) read_as += " (" + engineering + ")";
  return fmt::format("{}: {} = {} is read as {}; write \"{} {}\" if that is what you mean", reading.where.Prefix(),
                     spec.key, written, read_as, written, meant->name);
}

// ---- a value of a key, in steps

KeyReading StartReading(const KeySpec& spec, const std::string& key, const YamlNode& node) {
  KeyReading reading;
  reading.key = key;
  reading.where = node.where;
  reading.type = node.type;
  reading.text = node.text;
  reading.spec = &spec;
  return reading;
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
  if (spec.kind == ValueKind::kOptionalNumber) expected += ", or 'none' (not given)";
  return expected;
}

void CheckType(KeyReading& entry) {
  const KeySpec& spec = *entry.spec;
  const bool scalar = entry.type == YamlNode::Type::kScalar;
  if (spec.kind == ValueKind::kBool) {
    const std::optional<bool> value = scalar ? ParseBool(entry.text) : std::nullopt;
    if (!value)
      Fail(entry.where, entry.key,
           fmt::format("expected true or false, got {}", Describe(entry.type, entry.text)));
    entry.value = *value ? 1.0 : 0.0;
    return;
  }
  if (spec.kind == ValueKind::kEnum) {
    const std::string allowed = Join(spec.enum_names, ", ");
    if (!scalar)
      Fail(entry.where, entry.key,
           fmt::format("expected one of {}; got {}", allowed, Describe(entry.type, entry.text)));
    for (std::size_t i = 0; i < spec.enum_names.size(); ++i) {
      if (spec.enum_names[i] == entry.text) {
        entry.value = static_cast<double>(i);
        return;
      }
    }
    if (ParseNumber(entry.text))
      Fail(entry.where, entry.key, fmt::format("expected one of {}; got the number {}", allowed, entry.text));
    Fail(entry.where, entry.key, NotOneOfMessage(entry.text, spec.enum_names));
  }
  // numbers
  if (!scalar)
    Fail(entry.where, entry.key,
         fmt::format("expected {}; got {}", ExpectedNumber(spec), Describe(entry.type, entry.text)));
  if ((spec.kind == ValueKind::kDerivedNumber && entry.text == "derived") ||
      (spec.kind == ValueKind::kOptionalNumber && entry.text == "none")) {
    entry.value = std::nullopt;
    return;
  }
  if (ParseBool(entry.text))
    Fail(entry.where, entry.key, fmt::format("expected {}; got the boolean '{}'", ExpectedNumber(spec), entry.text));
  entry.number = SplitNumberAndUnit(entry.text);
  if (!entry.number)
    Fail(entry.where, entry.key, fmt::format("expected {}; got '{}'", ExpectedNumber(spec), entry.text));
  if (spec.kind == ValueKind::kInteger && entry.number->number != std::floor(entry.number->number))
    Fail(entry.where, entry.key, fmt::format("must be an integer, got {}", entry.text));
}

void CheckUnit(KeyReading& entry) {
  const KeySpec& spec = *entry.spec;
  if (!entry.number) return;  // not a number kind, or 'derived'
  const std::string& unit_name = entry.number->unit;
  if (unit_name.empty()) {
    entry.value = entry.number->number;  // a bare number is SI
    return;
  }
  if (spec.dimension == Dimension::kDimensionless)
    Fail(entry.where, entry.key, fmt::format("is a plain number: write it without a unit (got unit '{}')", unit_name));
  const std::string allowed = JoinedUnitNamesFor(spec.dimension);
  entry.unit = FindUnit(unit_name);
  if (!entry.unit)
    Fail(entry.where, entry.key,
         fmt::format("unknown unit '{}'; {} is {}: use {} (or a bare number in {})", unit_name, entry.key,
                     DimensionDescription(spec.dimension), allowed, spec.SiUnit()));
  const std::vector<std::string_view> names = UnitNamesFor(spec.dimension);
  if (std::find(names.begin(), names.end(), entry.unit->name) == names.end())
    Fail(entry.where, entry.key,
         fmt::format("unit '{}' is for {}, but {} is {}: use {}", unit_name, DimensionDescription(entry.unit->dimension),
                     entry.key, DimensionDescription(spec.dimension), allowed));
  entry.value = ToSi(*entry.unit, entry.number->number_text);
  if (!entry.value) Fail(entry.where, entry.key, fmt::format("'{}' is beyond the range of a number", Trim(entry.text)));
}

void CheckRange(const KeyReading& entry) {
  const KeySpec& spec = *entry.spec;
  if (!entry.value || spec.kind == ValueKind::kBool || spec.kind == ValueKind::kEnum) return;
  const double value = *entry.value;
  if (spec.range.Contains(value)) return;
  std::string got = FormatNumber(value);
  if (!spec.SiUnit().empty()) got += " " + std::string(spec.SiUnit());
  if (entry.unit && entry.unit->name != spec.SiUnit()) got += fmt::format(" (written as '{}')", Trim(entry.text));
  Fail(entry.where, entry.key,
       fmt::format("must be {}, got {}{}", spec.range.Describe(spec.SiUnit()), got, BareNumberHint(entry)));
}

KeyReading ReadKeyValue(const KeySpec& spec, const std::string& key, const YamlNode& node, bool check_range) {
  KeyReading reading = StartReading(spec, key, node);
  CheckType(reading);
  CheckUnit(reading);
  if (check_range) CheckRange(reading);
  return reading;
}

std::string WithSiUnit(const KeySpec& spec, double value) {
  std::string text = FormatNumber(value);
  if (!spec.SiUnit().empty()) text += " " + std::string(spec.SiUnit());
  return text;
}

}  // namespace tdb::cli
