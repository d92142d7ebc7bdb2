// The one CSV dialect of tdb's files (timeseries.csv, evaluations.csv, traces.csv, measured recordings): cells
// separated by commas, a cell in double quotes may hold commas and doubled quotes (RFC 4180), a trailing CR is
// ignored. Readers of whole files build on this: the located reader of recordings (cli/measured_data.h), the
// resume of an optimization (cli/optimize_run.cc) and the reports' tables (report/report_html.h).
#ifndef TDB_CLI_CSV_H_
#define TDB_CLI_CSV_H_

#include <string>
#include <string_view>
#include <vector>

namespace tdb::cli {

struct CsvCell {
  std::string text;  // without its quotes; surrounding blanks kept (the caller decides)
  int column = 1;    // 1-based character column of the cell's first non-blank character, for messages
};

// One line split into its cells (at least one, the empty line gives one empty cell).
std::vector<CsvCell> SplitCsvCells(std::string_view line);

// The same, texts only.
std::vector<std::string> SplitCsvLine(std::string_view line);

// A cell as written: in double quotes (inner quotes doubled, line breaks as blanks) when `always` or when the
// text needs them (a comma, a quote, a line break, leading or trailing blanks); as is otherwise.
std::string CsvField(std::string_view text, bool always = false);

// A number as tdb's CSV files write it: the shortest decimal that reads back to the same double ("0.0003",
// "100000000", "0.046436143954181", "1.5e-07"; the digits of std::to_chars without a precision), so that a value
// round-trips bit for bit (evaluations.csv is replayed into a cache keyed on the design's SI values) without 17
// digits of noise. A non-finite value is the empty cell.
std::string CsvNumber(double value);

// The inverse: the double of a cell CsvNumber wrote (std::from_chars, exact and independent of the locale), NaN
// for the empty cell or one that is not a whole number (leading and trailing blanks are allowed).
double ParseCsvNumber(std::string_view cell);

}  // namespace tdb::cli

#endif  // TDB_CLI_CSV_H_
