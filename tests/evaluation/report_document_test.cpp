#include "evaluation/report_document.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace pbvs {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ReportDocument Sample(const std::string& plot) {
  ReportDocument doc;
  doc.Heading(2, "Run <one>");
  doc.Text("first line");
  doc.Text("second & last");
  doc.Table({"state", "from (s)"}, {{"EXCITE", "1.000"}, {"SERVO", "4.000"}});
  doc.Plots({plot});
  return doc;
}

TEST(ReportDocumentTest, Base64IsRfc4648) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\0\xff", 2)), "AP8=");
}

TEST(ReportDocumentTest, MarkdownHasTheTableLinesAndImagesRelativeToTheReport) {
  std::ostringstream summary;
  RenderMarkdown(Sample("/run/dir/model_error.png"), /*images=*/false, "", summary);
  EXPECT_TRUE(Contains(summary.str(), "## Run <one>\n\nfirst line  \nsecond & last  \n\n"))
      << summary.str();
  EXPECT_TRUE(Contains(summary.str(), "| state | from (s) |\n|---|---|\n| EXCITE | 1.000 |\n"));
  EXPECT_TRUE(Contains(summary.str(), "plots:\n  /run/dir/model_error.png\n"));
  std::ostringstream report;
  RenderMarkdown(Sample("/run/dir/model_error.png"), /*images=*/true, "/run/dir", report);
  EXPECT_TRUE(Contains(report.str(), "![model_error](model_error.png)\n")) << report.str();
}

TEST(ReportDocumentTest, HtmlEmbedsEveryPlotAndEscapesText) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pbvs_report_doc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string png = (dir / "model_error.png").string();
  const std::string bytes = std::string("\x89PNG\r\n\x1a\n", 8) + "rest of the image";
  std::ofstream(png, std::ios::binary) << bytes;
  std::ostringstream html;
  RenderHtml(Sample(png), "a <run>", html);
  const std::string page = html.str();
  EXPECT_TRUE(Contains(page, "<title>a &lt;run&gt;</title>"));
  EXPECT_TRUE(Contains(page, "<h2>Run &lt;one&gt;</h2>"));
  EXPECT_TRUE(Contains(page, "<p>second &amp; last</p>"));
  EXPECT_TRUE(Contains(page, "<th>state</th><th>from (s)</th>"));
  EXPECT_TRUE(Contains(page, "<td>SERVO</td><td>4.000</td>"));
  EXPECT_TRUE(Contains(page, "src=\"data:image/png;base64," + Base64(bytes) + "\""));
  EXPECT_FALSE(Contains(page, png));  // nothing refers to a file outside the page

  // A plot that is not there, or not a PNG, is said in words: never a broken image.
  std::ofstream(png, std::ios::binary) << "not a png";
  std::ostringstream broken;
  RenderHtml(Sample(png), "run", broken);
  EXPECT_FALSE(Contains(broken.str(), "<img"));
  EXPECT_TRUE(Contains(broken.str(), "no PNG could be read"));
  std::filesystem::remove_all(dir);
}

TEST(ReportDocumentTest, ARowOfTheWrongWidthIsRefused) {
  ReportDocument doc;
  EXPECT_THROW(doc.Table({"a", "b"}, {{"1"}}), std::invalid_argument);
}

}  // namespace
}  // namespace pbvs
