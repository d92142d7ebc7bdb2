#include "report/gnuplot.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>

namespace tdb::report {
namespace {

namespace fs = std::filesystem;

// A scratch folder removed on exit from the scope.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "tdb-plot-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw PlotError("cannot create a temporary folder for gnuplot");
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// gnuplot's SVG is a standalone document; inline SVG in HTML5 needs none of its prolog or namespaces, and
// the report must carry no URL at all.
std::string InlineSvg(std::string svg) {
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos) throw PlotError("gnuplot wrote no <svg> element");
  svg = svg.substr(start);
  svg = std::regex_replace(svg, std::regex(R"(\s+xmlns(:\w+)?="[^"]*")"), "");
  svg = std::regex_replace(svg, std::regex(R"(<script[\s\S]*?</script>)"), "");
  // xlink:href lost its namespace: plain href is what HTML5 SVG reads
  svg = std::regex_replace(svg, std::regex(R"(xlink:href=)"), "href=");
  return svg;
}

}  // namespace

std::vector<std::size_t> Thin(std::size_t rows, std::size_t limit) {
  std::vector<std::size_t> keep;
  if (rows == 0) return keep;
  if (rows <= limit || limit < 2) {
    for (std::size_t i = 0; i < rows; ++i) keep.push_back(i);
    return keep;
  }
  for (std::size_t k = 0; k < limit; ++k) keep.push_back(k * (rows - 1) / (limit - 1));
  return keep;
}

std::string RenderSvg(const Plot& plot) {
  ScratchFolder scratch;
  std::ostringstream script;
  script << fmt::format("set terminal svg size {},{} noenhanced font 'Helvetica,11' linewidth 1 background '#ffffff'\n",
                        plot.width, plot.height);
  script << "set output " << Quote((scratch.path() / "plot.svg").string()) << "\n";
  script << "set title " << Quote(plot.title) << "\n";
  script << "set xlabel " << Quote(plot.x_label) << "\nset ylabel " << Quote(plot.y_label) << "\n";
  script << "set grid lc rgb '#dddddd'\nset key top right opaque\nset border lc rgb '#444444'\n";
  script << plot.extra << "\n";
  std::vector<std::string> clauses;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const PlotSeries& series = plot.series[s];
    const fs::path data = scratch.path() / fmt::format("series{}.dat", s);
    std::ofstream out(data);
    const std::size_t rows = series.columns.empty() ? 0 : series.columns.front().size();
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < series.columns.size(); ++c) out << (c ? " " : "") << fmt::format("{}", series.columns[c][r]);
      out << "\n";
    }
    if (rows == 0) out << "NaN NaN\n";  // an empty curve still plots (and says nothing)
    clauses.push_back(fmt::format("{} using {} with {} title {}", Quote(data.string()), series.using_clause,
                                  series.style, Quote(series.title)));
  }
  script << "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) script << (i ? ", \\\n     " : "") << clauses[i];
  script << "\n";
  const fs::path script_file = scratch.path() / "plot.gp";
  std::ofstream(script_file) << script.str();

  const std::string command = fmt::format("gnuplot {} 2>{}", Quote(script_file.string()),
                                          Quote((scratch.path() / "gnuplot.err").string()));
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::ifstream err(scratch.path() / "gnuplot.err");
    std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    if (status == 127 * 256 || message.find("not found") != std::string::npos)
      throw PlotError("gnuplot is not installed: the report's plots need it (apt-get install gnuplot-nox)");
    throw PlotError("gnuplot failed on plot '" + plot.title + "': " + message);
  }
  std::ifstream in(scratch.path() / "plot.svg");
  std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return InlineSvg(svg);
}

}  // namespace tdb::report
