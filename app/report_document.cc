#include "app/report_document.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace furrow {
namespace {

// A Markdown table cell: pipes escaped, line breaks as spaces.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Backticks become <code>, the rest is escaped.
std::string Inline(const std::string& text) {
  std::string out;
  bool code = false;
  size_t start = 0;
  for (size_t i = text.find('`'); i != std::string::npos; i = text.find('`', start)) {
    out += Escape(text.substr(start, i - start));
    out += code ? "</code>" : "<code>";
    code = !code;
    start = i + 1;
  }
  out += Escape(text.substr(start));
  if (code) out += "</code>";  // an unmatched backtick: close what it opened
  return out;
}

// Verdict cells get a colour in the page.
std::string VerdictClass(const std::string& text) {
  if (text == "holds") return " class=\"holds\"";
  if (text == "does not hold") return " class=\"fails\"";
  if (text.rfind("not resolved", 0) == 0) return " class=\"open\"";
  return "";
}

constexpr const char* kStyle =
    "body{font-family:'DejaVu Sans',sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;"
    "color:#222;line-height:1.45}"
    "table{border-collapse:collapse;margin:1em 0;font-size:0.9em}"
    "th,td{border:1px solid #bbb;padding:0.3em 0.6em;vertical-align:top;text-align:left}"
    "th{background:#eee}td.holds{background:#d9f2d9}td.fails{background:#f6d5d5}"
    "td.open{background:#f3ecd0}figure{margin:1.5em 0}img{max-width:100%;"
    "border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}"
    "code{background:#f3f3f3;padding:0 0.2em}";

}  // namespace

void ReportDocument::Heading(int level, std::string text) {
  ReportBlock b;
  b.kind = ReportBlock::kHeading;
  b.level = level;
  b.text = std::move(text);
  blocks.push_back(std::move(b));
}

void ReportDocument::Paragraph(std::string text) {
  ReportBlock b;
  b.kind = ReportBlock::kParagraph;
  b.text = std::move(text);
  blocks.push_back(std::move(b));
}

void ReportDocument::List(std::vector<std::string> items) {
  ReportBlock b;
  b.kind = ReportBlock::kList;
  b.items = std::move(items);
  blocks.push_back(std::move(b));
}

void ReportDocument::Table(std::vector<std::string> header,
                           std::vector<std::vector<std::string>> rows) {
  ReportBlock b;
  b.kind = ReportBlock::kTable;
  b.items = std::move(header);
  b.rows = std::move(rows);
  blocks.push_back(std::move(b));
}

void ReportDocument::Figure(std::string file, std::string title, std::string caption) {
  ReportBlock b;
  b.kind = ReportBlock::kFigure;
  b.file = std::move(file);
  b.text = std::move(title);
  b.caption = std::move(caption);
  blocks.push_back(std::move(b));
}

std::string RenderMarkdown(const ReportDocument& doc) {
  std::ostringstream out;
  out << "# " << doc.title << "\n";
  for (const ReportBlock& b : doc.blocks) {
    out << "\n";
    switch (b.kind) {
      case ReportBlock::kHeading:
        out << std::string(static_cast<size_t>(b.level), '#') << " " << b.text << "\n";
        break;
      case ReportBlock::kParagraph:
        out << b.text << "\n";
        break;
      case ReportBlock::kList:
        for (const std::string& item : b.items) out << "- " << item << "\n";
        break;
      case ReportBlock::kTable:
        out << "|";
        for (const std::string& h : b.items) out << " " << Cell(h) << " |";
        out << "\n|";
        for (size_t k = 0; k < b.items.size(); ++k) out << "---|";
        out << "\n";
        for (const auto& row : b.rows) {
          out << "|";
          for (const std::string& c : row) out << " " << Cell(c) << " |";
          out << "\n";
        }
        break;
      case ReportBlock::kFigure:
        out << "![" << b.text << "](" << b.file << ")\n\n*" << b.text << ".* " << b.caption << "\n";
        break;
    }
  }
  return out.str();
}

std::string Base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string code;
  code.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    // Three bytes (zero-padded at the end) make four 6-bit digits; '=' pads the last group.
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t group = 0;
    for (size_t k = 0; k < 3; ++k) {
      group = group << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (size_t k = 0; k < 4; ++k) {
      code += k <= n ? kDigits[(group >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return code;
}

std::string RenderHtml(const ReportDocument& doc, const std::string& figure_dir) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << Escape(doc.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>"
      << Inline(doc.title) << "</h1>\n";
  for (const ReportBlock& b : doc.blocks) {
    switch (b.kind) {
      case ReportBlock::kHeading:
        out << "<h" << b.level << ">" << Inline(b.text) << "</h" << b.level << ">\n";
        break;
      case ReportBlock::kParagraph:
        out << "<p>" << Inline(b.text) << "</p>\n";
        break;
      case ReportBlock::kList:
        out << "<ul>\n";
        for (const std::string& item : b.items) out << "<li>" << Inline(item) << "</li>\n";
        out << "</ul>\n";
        break;
      case ReportBlock::kTable:
        out << "<table>\n<tr>";
        for (const std::string& h : b.items) out << "<th>" << Inline(h) << "</th>";
        out << "</tr>\n";
        for (const auto& row : b.rows) {
          out << "<tr>";
          for (const std::string& c : row)
            out << "<td" << VerdictClass(c) << ">" << Inline(c) << "</td>";
          out << "</tr>\n";
        }
        out << "</table>\n";
        break;
      case ReportBlock::kFigure: {
        std::ifstream png(std::filesystem::path(figure_dir) / b.file, std::ios::binary);
        std::ostringstream bytes;
        bytes << png.rdbuf();
        out << "<figure>\n";
        if (png && !bytes.str().empty()) {
          out << "<img alt=\"" << Escape(b.text) << "\" src=\"data:image/png;base64,"
              << Base64(bytes.str()) << "\">\n";
        } else {
          out << "<p>(" << Escape(b.file) << " could not be read)</p>\n";
        }
        out << "<figcaption><b>" << Inline(b.text) << ".</b> " << Inline(b.caption)
            << "</figcaption>\n</figure>\n";
        break;
      }
    }
  }
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace furrow
