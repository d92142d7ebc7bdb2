#include "cli/csv.h"

#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/compile.h>
#include <fmt/format.h>

namespace tdb::cli {

std::vector<CsvCell> SplitCsvCells(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::vector<CsvCell> cells(1);
  bool quoted = false;
  bool started = false;  // a non-blank character of the current cell was seen
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (!started && c != ' ' && c != '\t') {
      started = true;
      cells.back().column = static_cast<int>(i) + 1;
    }
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back().text += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back().text += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
      cells.back().column = static_cast<int>(i) + 2;
      started = false;
    } else {
      cells.back().text += c;
    }
  }
  return cells;
}

std::vector<std::string> SplitCsvLine(std::string_view line) {
  std::vector<std::string> texts;
  for (CsvCell& cell : SplitCsvCells(line)) texts.push_back(std::move(cell.text));
  return texts;
}

std::string CsvField(std::string_view text, bool always) {
  const bool needs = always || text.find_first_of(",\"\r\n") != std::string_view::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!needs) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

std::string CsvNumber(double value) {
  // fmt's shortest round-trip form (Dragonbox), as timeseries.csv and study.yaml write numbers: the same digits
  // as std::to_chars without a precision, but "0.0003" rather than "3e-04" (fixed notation up to 1e16)
  return std::isfinite(value) ? fmt::format(FMT_COMPILE("{}"), value) : std::string();
}

double ParseCsvNumber(std::string_view cell) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
  while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
  if (cell.empty()) return kNaN;
  // from_chars takes no leading '+' (a number written by hand may have one)
  if (cell.size() > 1 && cell.front() == '+' && cell[1] != '-') cell.remove_prefix(1);
  double value = kNaN;
  const std::from_chars_result read = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  return read.ec == std::errc() && read.ptr == cell.data() + cell.size() ? value : kNaN;
}

}  // namespace tdb::cli
