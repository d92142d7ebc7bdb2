#include "study/study.h"

#include <stdexcept>

namespace tdb::study {
namespace {

struct KindName {
  StudyKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {StudyKind::kSimulate, "simulate"},
    {StudyKind::kSweep, "sweep"},
    {StudyKind::kOptimize, "optimize"},
    {StudyKind::kCalibrate, "calibrate"},
};

}  // namespace

const char* StudyKindName(StudyKind kind) {
  for (const KindName& entry : kKindNames)
    if (entry.kind == kind) return entry.name;
  return "?";
}

std::optional<StudyKind> ParseStudyKind(std::string_view name) {
  for (const KindName& entry : kKindNames)
    if (name == entry.name) return entry.kind;
  return std::nullopt;
}

const std::vector<StudyKind>& AllStudyKinds() {
  static const std::vector<StudyKind> kinds = [] {
    std::vector<StudyKind> all;
    for (const KindName& entry : kKindNames) all.push_back(entry.kind);
    return all;
  }();
  return kinds;
}

StudyParameters WithOverrides(const StudyParameters& base, const Overrides& overrides) {
  StudyParameters parameters = base;
  for (const auto& [key, value] : overrides) {
    const KeySpec* spec = FindKey(key);
    if (!spec) throw std::logic_error("'" + key + "' is not a model key");
    spec->set(parameters, value);
  }
  return parameters;
}

std::size_t SweepDefinition::CaseCount() const {
  if (parameters.empty()) return 0;
  std::size_t count = 1;
  for (const SweepParameter& parameter : parameters) count *= parameter.values.size();
  return count;
}

}  // namespace tdb::study
