#include "cli/csv.h"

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

}  // namespace tdb::cli
