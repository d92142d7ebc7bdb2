// What the report tests of every study kind check alike: a well-formed, self-contained HTML page, its <h2>
// sections, and its plots, each one a valid inline SVG with the axis labels (with units) it must carry.
#ifndef TDB_TESTS_CLI_REPORT_TEST_SUPPORT_H_
#define TDB_TESTS_CLI_REPORT_TEST_SUPPORT_H_

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tdb_test {

inline int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// Opens with the HTML5 doctype, every structural tag balanced, no URL, no script, no external resource.
inline void ExpectWellFormedAndSelfContained(const std::string& html) {
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* tag : {"html", "head", "body", "table", "svg", "figure", "tr", "ul", "div"})
    EXPECT_EQ(Count(html, std::string("<") + tag + ">") + Count(html, std::string("<") + tag + " "),
              Count(html, std::string("</") + tag + ">"))
        << "unbalanced <" << tag << ">";
  EXPECT_THAT(html, ::testing::Not(::testing::HasSubstr("http://")));
  EXPECT_THAT(html, ::testing::Not(::testing::HasSubstr("https://")));
  EXPECT_FALSE(std::regex_search(html, std::regex(R"(\ssrc\s*=)")));
  EXPECT_THAT(html, ::testing::Not(::testing::HasSubstr("<script")));
  EXPECT_THAT(html, ::testing::Not(::testing::HasSubstr("<link")));
}

inline void ExpectSections(const std::string& html, const std::vector<std::string>& sections) {
  for (const std::string& section : sections) EXPECT_THAT(html, ::testing::HasSubstr("<h2>" + section)) << section;
}

// The inline <svg>...</svg> elements of the page, in order.
inline std::vector<std::string> SvgElements(const std::string& html) {
  std::vector<std::string> svgs;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 4)) {
    const std::size_t end = html.find("</svg>", at);
    if (end == std::string::npos) break;
    svgs.push_back(html.substr(at, end + 6 - at));
  }
  return svgs;
}

// A gnuplot SVG with a size, a viewBox, drawn paths, and each of `labels` (axis labels with units) as text.
inline void ExpectValidSvgWithLabels(const std::string& svg, const std::vector<std::string>& labels) {
  EXPECT_TRUE(std::regex_search(svg, std::regex(R"(^<svg[^>]*\swidth="\d+"[^>]*\sheight="\d+")")));
  EXPECT_THAT(svg, ::testing::HasSubstr("viewBox="));
  EXPECT_GE(Count(svg, "<path"), 2) << "no curves drawn";
  EXPECT_EQ(Count(svg, "<svg"), 1);
  for (const std::string& label : labels) EXPECT_THAT(svg, ::testing::HasSubstr(">" + label + "<")) << label;
}

inline bool ChromiumInstalled() { return std::system("command -v chromium > /dev/null 2>&1") == 0; }

// Headless Chromium's screenshot of a page (the flags report/report.cc starts it with) at 1280 x 2000; its PNG size in bytes,
// 0 when Chromium failed.
inline std::uintmax_t ScreenshotBytes(const std::filesystem::path& page, const std::filesystem::path& scratch) {
  std::filesystem::create_directories(scratch);
  const std::filesystem::path png = scratch / "screenshot.png";
  std::filesystem::remove(png);
  const std::string command =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
      (scratch / "profile").string() + " --screenshot=" + png.string() + " --window-size=1280,2000 file://" +
      std::filesystem::absolute(page).string() + " > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0 || !std::filesystem::exists(png)) return 0;
  return std::filesystem::file_size(png);
}

// The report renders as a page with content: its screenshot is several times the size of a blank page's
// (PNG compresses a uniform page to almost nothing; tables, text and plots do not compress so).
inline void ExpectRendersNonBlank(const std::filesystem::path& report, const std::filesystem::path& scratch) {
  const std::filesystem::path blank = scratch / "blank.html";
  std::filesystem::create_directories(scratch);
  { std::ofstream(blank) << "<!DOCTYPE html><html><body></body></html>\n"; }
  const std::uintmax_t empty = ScreenshotBytes(blank, scratch / "blank");
  const std::uintmax_t page = ScreenshotBytes(report, scratch / "page");
  ASSERT_GT(empty, 0u) << "chromium failed on a blank page";
  ASSERT_GT(page, 0u) << "chromium failed on " << report;
  EXPECT_GT(page, 5 * empty) << "the rendered report looks blank: " << page << " bytes against " << empty;
}

}  // namespace tdb_test

#endif  // TDB_TESTS_CLI_REPORT_TEST_SUPPORT_H_
