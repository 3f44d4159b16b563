#include "evaluation/report_document.h"

#include <openssl/evp.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace pbvs {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A PNG starts with these 8 bytes; anything else would show as a broken image.
bool IsPng(const std::string& bytes) {
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0;
}

std::string Relative(const std::string& path, const std::string& base) {
  if (base.empty()) return path;
  std::error_code error;
  const std::filesystem::path relative =
      std::filesystem::relative(std::filesystem::path(path), std::filesystem::path(base), error);
  return error || relative.empty() ? path : relative.string();
}

}  // namespace

void ReportDocument::Heading(int level, const std::string& text) {
  ReportBlock block;
  block.kind = ReportBlock::Kind::kHeading;
  block.level = level;
  block.text = text;
  blocks_.push_back(std::move(block));
}

void ReportDocument::Text(const std::string& line) {
  ReportBlock block;
  block.kind = ReportBlock::Kind::kText;
  block.text = line;
  blocks_.push_back(std::move(block));
}

void ReportDocument::Table(std::vector<std::string> header,
                           std::vector<std::vector<std::string>> rows) {
  for (const std::vector<std::string>& row : rows) {
    if (row.size() != header.size()) {
      throw std::invalid_argument("report table: expected rows of " +
                                  std::to_string(header.size()) + " cells, received " +
                                  std::to_string(row.size()));
    }
  }
  ReportBlock block;
  block.kind = ReportBlock::Kind::kTable;
  block.header = std::move(header);
  block.rows = std::move(rows);
  blocks_.push_back(std::move(block));
}

void ReportDocument::Plots(std::vector<std::string> paths) {
  ReportBlock block;
  block.kind = ReportBlock::Kind::kPlots;
  block.paths = std::move(paths);
  blocks_.push_back(std::move(block));
}

void RenderMarkdown(const ReportDocument& document, bool images, const std::string& relative_to,
                    std::ostream& out) {
  ReportBlock::Kind previous = ReportBlock::Kind::kHeading;
  bool first = true;
  for (const ReportBlock& block : document.blocks()) {
    // Blank lines around headings, tables and plots; text lines follow each other.
    if (!first && (block.kind != ReportBlock::Kind::kText || previous != ReportBlock::Kind::kText)) {
      out << "\n";
    }
    first = false;
    previous = block.kind;
    switch (block.kind) {
      case ReportBlock::Kind::kHeading:
        out << std::string(static_cast<size_t>(block.level), '#') << " " << block.text << "\n";
        break;
      case ReportBlock::Kind::kText:
        // Two trailing spaces: a Markdown line break, so the lines stay lines when rendered.
        out << block.text << "  \n";
        break;
      case ReportBlock::Kind::kTable: {
        out << "|";
        for (const std::string& cell : block.header) out << " " << cell << " |";
        out << "\n|";
        for (size_t i = 0; i < block.header.size(); ++i) out << "---|";
        out << "\n";
        for (const std::vector<std::string>& row : block.rows) {
          out << "|";
          for (const std::string& cell : row) out << " " << cell << " |";
          out << "\n";
        }
        break;
      }
      case ReportBlock::Kind::kPlots:
        if (!images) out << "plots:\n";
        for (const std::string& path : block.paths) {
          if (images) {
            const std::string name = Relative(path, relative_to);
            out << "![" << std::filesystem::path(path).stem().string() << "](" << name << ")\n";
          } else {
            out << "  " << path << "\n";
          }
        }
        break;
    }
  }
}

void RenderHtml(const ReportDocument& document, const std::string& title, std::ostream& out) {
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << HtmlEscaped(title) << "</title>\n<style>\n"
      << "body { font-family: sans-serif; margin: 1.5em; color: #222; }\n"
      << "table { border-collapse: collapse; margin: 0.5em 0 1em; }\n"
      << "th, td { border: 1px solid #bbb; padding: 0.2em 0.6em; text-align: right; }\n"
      << "th { background: #eee; }\n"
      << "p { margin: 0.2em 0; }\n"
      << ".plots { display: flex; flex-wrap: wrap; gap: 1em; }\n"
      << ".plots figure { margin: 0; flex: 1 1 45%; min-width: 420px; }\n"
      << ".plots img { width: 100%; height: auto; border: 1px solid #ddd; }\n"
      << "</style>\n</head>\n<body>\n";
  for (const ReportBlock& block : document.blocks()) {
    switch (block.kind) {
      case ReportBlock::Kind::kHeading:
        out << "<h" << block.level << ">" << HtmlEscaped(block.text) << "</h" << block.level
            << ">\n";
        break;
      case ReportBlock::Kind::kText:
        out << "<p>" << HtmlEscaped(block.text) << "</p>\n";
        break;
      case ReportBlock::Kind::kTable:
        out << "<table>\n<tr>";
        for (const std::string& cell : block.header) out << "<th>" << HtmlEscaped(cell) << "</th>";
        out << "</tr>\n";
        for (const std::vector<std::string>& row : block.rows) {
          out << "<tr>";
          for (const std::string& cell : row) out << "<td>" << HtmlEscaped(cell) << "</td>";
          out << "</tr>\n";
        }
        out << "</table>\n";
        break;
      case ReportBlock::Kind::kPlots:
        out << "<div class=\"plots\">\n";
        for (const std::string& path : block.paths) {
          const std::string name = std::filesystem::path(path).filename().string();
          const std::string bytes = ReadFile(path);
          if (!IsPng(bytes)) {
            out << "<p>plot " << HtmlEscaped(name) << ": no PNG could be read from "
                << HtmlEscaped(path) << "</p>\n";
            continue;
          }
          out << "<figure><img alt=\"" << HtmlEscaped(name) << "\" src=\"data:image/png;base64,"
              << Base64(bytes) << "\"><figcaption>" << HtmlEscaped(name)
              << "</figcaption></figure>\n";
        }
        out << "</div>\n";
        break;
    }
  }
  out << "</body>\n</html>\n";
}

std::string Base64(const std::string& bytes) {
  std::string encoded(4 * ((bytes.size() + 2) / 3), '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(encoded.data()),
                                reinterpret_cast<const unsigned char*>(bytes.data()),
                                static_cast<int>(bytes.size()));
  encoded.resize(static_cast<size_t>(n));
  return encoded;
}

std::string HtmlEscaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace pbvs
