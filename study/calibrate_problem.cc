#include "study/calibrate_problem.h"

#include <algorithm>
#include <filesystem>

namespace tdb::study {
namespace {

// (key, value) pairs applied to a model through the key registry
void Apply(const std::vector<std::pair<const KeySpec*, double>>& sets, ModelParameters* model) {
  StudyParameters wrapped;
  wrapped.model = *model;
  for (const auto& [spec, value] : sets) spec->set(wrapped, value);
  *model = wrapped.model;
}

}  // namespace

calibration::CalibrationProblem BuildCalibrationProblem(const CalibrateDefinition& definition,
                                                        const StudyParameters& base) {
  calibration::CalibrationProblem problem;
  problem.model = base.model;
  for (const CalibrateDrop& drop : definition.drops) {
    calibration::MeasuredDrop measured;
    measured.name = drop.name.empty() ? std::filesystem::path(drop.file).filename().string() : drop.name;
    measured.channels = drop.measured;
    measured.options = base.options;
    measured.options.duration = drop.duration;
    measured.estimate_time_offset = drop.estimate_time_offset;
    measured.time_offset_bound = drop.time_offset_bound;
    measured.options.output_interval = std::min(base.options.output_interval, 1e-4);
    std::vector<std::pair<const KeySpec*, double>> sets;
    for (const auto& [key, value] : drop.set)
      if (const KeySpec* spec = FindKey(key)) sets.emplace_back(spec, value);
    if (!sets.empty()) measured.scenario = [sets](ModelParameters* model) { Apply(sets, model); };
    problem.drops.push_back(std::move(measured));
  }
  for (const CalibrateParameter& parameter : definition.parameters) {
    const KeySpec* spec = FindKey(parameter.key);
    calibration::FittedParameter fitted;
    fitted.name = parameter.key;
    fitted.unit = spec ? std::string(spec->SiUnit()) : std::string();
    // an unknown key leaves `apply` empty, which CalibrationProblem::IsValid reports
    if (spec) fitted.apply = [spec](ModelParameters* model, double value) { Apply({{spec, value}}, model); };
    fitted.initial = parameter.initial;
    fitted.lower = parameter.lower;
    fitted.upper = parameter.upper;
    fitted.log_scale = parameter.log_scale;
    problem.parameters.push_back(std::move(fitted));
  }
  problem.time_series = definition.time_series;
  problem.features = definition.features;
  return problem;
}

}  // namespace tdb::study
