// The report as a list of plain blocks (headings, paragraphs, lists, tables, figures),
// written twice from the same content: as Markdown (report.md, figures linked as files
// next to it) and as one self-contained HTML page (report.html, figures embedded as
// base64 PNG data URIs, inline style, nothing fetched from a network).
#pragma once

#include <string>
#include <vector>

namespace furrow {

struct ReportBlock {
  enum Kind { kHeading, kParagraph, kList, kTable, kFigure };
  Kind kind = kParagraph;
  int level = 2;                               // heading: 1..3
  std::string text;                            // heading, paragraph, figure title
  std::vector<std::string> items;              // list items; table header
  std::vector<std::vector<std::string>> rows;  // table rows
  std::string file, caption;                   // figure: PNG next to the report
};

struct ReportDocument {
  std::string title;
  std::vector<ReportBlock> blocks;

  void Heading(int level, std::string text);
  void Paragraph(std::string text);
  void List(std::vector<std::string> items);
  void Table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  void Figure(std::string file, std::string title, std::string caption);
};

std::string RenderMarkdown(const ReportDocument& doc);
// Figures are read from `figure_dir` and embedded; a missing one is said in its place.
std::string RenderHtml(const ReportDocument& doc, const std::string& figure_dir);

// Base64 of bytes (RFC 4648, with padding), without line breaks: the figures of the
// self-contained page. Fifteen lines here rather than a new dependency (Debian's libb64)
// for one call; tested against the RFC's vectors (report_document_test.cc).
std::string Base64(const std::string& bytes);

}  // namespace furrow
