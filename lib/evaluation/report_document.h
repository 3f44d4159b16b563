#pragma once
// A run report as a document of blocks (headings, lines of text, tables, plots), written
// once and rendered twice: as Markdown (report.md, the terminal summary) and as one
// self-contained HTML page (report.html: the tables, and the plots embedded as base64 PNG
// data, side by side), so a browser shows every figure with no other file.

#include <iosfwd>
#include <string>
#include <vector>

namespace pbvs {

struct ReportBlock {
  enum class Kind { kHeading, kText, kTable, kPlots };
  Kind kind = Kind::kText;
  int level = 2;                                 // kHeading: 2 = "##", 3 = "###"
  std::string text;                              // kHeading, kText
  std::vector<std::string> header;               // kTable
  std::vector<std::vector<std::string>> rows;    // kTable, each as wide as header
  std::vector<std::string> paths;                // kPlots: PNG files
};

class ReportDocument {
 public:
  void Heading(int level, const std::string& text);
  void Text(const std::string& line);
  void Table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  void Plots(std::vector<std::string> paths);
  const std::vector<ReportBlock>& blocks() const { return blocks_; }

 private:
  std::vector<ReportBlock> blocks_;
};

// Markdown. Plots as images named relative to `relative_to` (the report's folder) when
// `images` is true, else as a list of their paths (the terminal summary).
void RenderMarkdown(const ReportDocument& document, bool images, const std::string& relative_to,
                    std::ostream& out);
// One HTML page with `title`; every plot read from its file and embedded (a plot that cannot
// be read is shown as a line saying so, never as a broken image). Text is escaped.
void RenderHtml(const ReportDocument& document, const std::string& title, std::ostream& out);

// RFC 4648 base64 of `bytes` (OpenSSL's encoder).
std::string Base64(const std::string& bytes);
// `text` with &, <, >, " escaped for HTML.
std::string HtmlEscaped(const std::string& text);

}  // namespace pbvs
