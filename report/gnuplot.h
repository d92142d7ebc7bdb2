// Plots for the design-review report, drawn by gnuplot (Debian's gnuplot-nox) as SVG and inlined.
#ifndef TDB_REPORT_GNUPLOT_H_
#define TDB_REPORT_GNUPLOT_H_

#include <stdexcept>
#include <string>
#include <vector>

namespace tdb::report {

// gnuplot is missing or failed; the message names the package to install.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One curve: columns of numbers (x, y[, more]) and how to draw them.
struct PlotSeries {
  std::vector<std::vector<double>> columns;  // columns[0] = x; all of one length
  std::string style = "lines lw 1.5";        // gnuplot `with` clause
  std::string title;                         // legend entry ("" for none)
  std::string using_clause = "1:2";          // gnuplot `using`
};

struct Plot {
  std::string title;
  std::string x_label;  // with unit, e.g. "t [s]"
  std::string y_label;  // with unit
  std::vector<PlotSeries> series;
  std::string extra;    // further gnuplot commands (ranges, size ratio, palette)
  int width = 640, height = 380;
};

// Renders the plot and returns an <svg> element fit to inline in HTML5: no XML prolog, no DOCTYPE, no
// namespace URLs, no scripts. Throws PlotError.
std::string RenderSvg(const Plot& plot);

// Keeps at most `limit` rows of equally spaced samples (always the first and last), so plots stay light.
std::vector<std::size_t> Thin(std::size_t rows, std::size_t limit);

}  // namespace tdb::report

#endif  // TDB_REPORT_GNUPLOT_H_
