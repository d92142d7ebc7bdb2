// `tdb compare`: finished runs side by side, the page a design review puts on the screen. One compared drop is
// a design in a drop case as a run computed it (a simulate run, or the baseline or the optimum of an optimize run in
// one of its scenarios); a group is the drops compared with one another, each against the first. This file works
// out what differs: the inputs (every model key, in engineering units), every metric with its difference against
// the first drop (absolute in the unit shown, and in %), every verdict side by side. Pure: the command line reads
// the run folders into ComparedDrop and writes, prints and draws what this returns.
#ifndef TDB_STUDY_COMPARE_H_
#define TDB_STUDY_COMPARE_H_

#include <string>
#include <vector>

#include "optim/design_problem.h"
#include "study/model_keys.h"
#include "study/verdicts.h"

namespace tdb::study {

// One drop of a comparison, as a finished run wrote it.
struct ComparedDrop {
  std::string label;   // the column heading: "baseline", "optimum", "runs/c02"
  std::string source;  // one line: where it comes from, "simulate run /tmp/a (status ok)"
  StudyParameters parameters;   // the model and simulation options of this drop (design and scenario applied)
  optim::MetricValues metrics;  // every metric by its optim::DesignMetricNames() name, SI; NaN: not applicable
  std::vector<Verdict> verdicts;  // as the run judged them
  std::string verdict;            // the worst state, "pass" ... as the run wrote it ("" when it wrote none)
  std::string timeseries;         // path of the drop's time series, "" when the run wrote none
};

// The drops compared with one another, each against the first.
struct CompareGroup {
  std::string title;  // "scenario drop_3000rpm", "every run"
  std::vector<ComparedDrop> drops;  // >= 2 (one alone is compared with nothing: the caller refuses it)
};

// A model key whose value is not the same in every drop of a group.
struct InputDifference {
  std::string key;                  // "tdb.radial_clearance"
  std::string si_unit;              // "m", "-" for a dimensionless key
  std::vector<std::string> values;  // per drop, as a person reads it: "0.3 mm", "1e+08 N/m", "derived", "LN_COBYLA"
  std::vector<std::string> si;      // per drop, as the effective study writes it in SI: "0.0003"
  bool derived = false;  // every drop has its derived default here: it follows from keys that differ
};

// How a metric is shown: shown = SI * scale + offset, in `unit` (spelt as a study file spells it: "kN", "mm",
// "rpm" is "r/min" here, "degC"); `offset` != 0 (a temperature in degC) has no percentage: a ratio of degrees
// Celsius means nothing.
struct MetricUnit {
  std::string unit;
  double scale = 1.0;
  double offset = 0.0;
};
// The unit tdb shows a metric in (N as kN, Pa as MPa, m as mm, rad/s as r/min, the peak temperatures in degC, the
// times of the impact phase in ms; the rest in SI), from its SI unit in study/metric_catalog.h.
MetricUnit MetricDisplayUnit(const std::string& metric);

// One metric side by side.
struct MetricComparison {
  std::string name;     // "peak_radial_force_N"
  std::string unit;     // the unit `shown` and `difference` are in (MetricDisplayUnit)
  std::string meaning;  // one line (study/metric_catalog.h)
  bool categorical = false;         // whirl_state: compared by its name only (`text`), no difference
  std::vector<double> si;           // per drop [SI]; NaN: not applicable
  std::vector<double> shown;        // per drop [unit]
  std::vector<double> difference;   // per drop: shown - shown of the first drop [unit] (0 for the first)
  std::vector<double> percent;      // per drop: 100 (si - si_first) / |si_first|; NaN where that means nothing
  std::vector<std::string> text;    // per drop as printed: "485.1", "synchronous_whirl", "n/a"
  bool differs = false;             // some drop differs from the first (beyond the relative kSameRelative)
  bool headline = false;            // one of the metrics a review looks at first (IsHeadlineMetric)
};

// Whether a metric is a headline one: the peak forces and stresses, the settled whirl, the bearing against its
// capacity, the excursion, the temperatures of the rings and balls, the end of a run-down. The terminal prints
// these; the report shows them first and every other metric after them.
bool IsHeadlineMetric(const std::string& metric);

// Two values closer than this (relative to the larger) are the same: the files keep 17 digits, so only a value
// computed again differently differs.
inline constexpr double kSameRelative = 1e-9;

// One verdict side by side.
struct VerdictComparison {
  std::string name;   // "static_safety"
  std::string title;  // "bearing static safety s0"
  std::vector<std::string> state;       // per drop "pass", "review", "fail", "not_judged"; "" when it has none
  std::vector<std::string> value_text;  // per drop, in engineering units
  std::string limit_text;               // the first drop's limit
  bool differs = false;                 // the states are not all the same
};

struct GroupComparison {
  CompareGroup group;                    // what was compared
  std::vector<InputDifference> inputs;   // empty: every input is equal
  std::vector<MetricComparison> metrics;  // every metric some drop has a value of, in the catalog's order
  std::vector<VerdictComparison> verdicts;  // in the order the drops list them, the first drop's first
};

// The column headings of a group's tables: the drops' labels when every one is short (16 characters at most),
// else the letters A, B, C, ... (the drops' list then says which drop each letter is), so that a table of several
// drops stays as wide as the page.
std::vector<std::string> ColumnHeadings(const CompareGroup& group);
bool HeadingsAreLetters(const CompareGroup& group);

// Compares the drops of a group: the inputs that differ, every metric (but the 0/1 whirl-state indicators, which
// whirl_state says, and the solver's counts, which are not the design's) and every verdict.
GroupComparison CompareDrops(const CompareGroup& group);

// A number as the comparison prints it: 4 significant digits, "n/a" for NaN.
std::string CompareNumber(double value);
// A difference: signed, 4 significant digits ("+12.5", "-463.1"); a percentage with one decimal ("-95.5 %").
std::string CompareDifference(double value);
std::string ComparePercent(double percent);

}  // namespace tdb::study

#endif  // TDB_STUDY_COMPARE_H_
