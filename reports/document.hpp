// The report's page and its Markdown twin, written side by side: sections,
// paragraphs, tables, figures and notes. Internal to reports/.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "reports/format.hpp"

namespace hst::report::detail {

using Rows = std::vector<std::vector<std::string>>;

class Document {
 public:
  void section(const std::string& id, const std::string& title) {
    html_ += "<h2 id=\"" + id + "\">" + escape(title) + "</h2>\n";
    md_ += "\n## " + title + "\n\n";
  }
  void subsection(const std::string& title, const std::string& id = "") {
    html_ += (id.empty() ? "<h3>" : "<h3 id=\"" + id + "\">") + escape(title) + "</h3>\n";
    md_ += "\n### " + title + "\n\n";
  }
  // Lines that each link to a section of the page; a nested line sits
  // under the line before it.
  struct LinkedLine {
    std::string text, id;
    bool nested = false;
  };
  void linked_list(const std::vector<LinkedLine>& lines) {
    html_ += "<ul>\n";
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const LinkedLine& line = lines[i];
      if (line.nested && (i == 0 || !lines[i - 1].nested)) html_ += "<ul>\n";
      html_ += "<li><a href=\"#" + line.id + "\">" + escape(line.text) + "</a></li>\n";
      if (line.nested && (i + 1 == lines.size() || !lines[i + 1].nested)) html_ += "</ul>\n";
      md_ += (line.nested ? "  - " : "- ") + line.text + "\n";
    }
    html_ += "</ul>\n";
    md_ += "\n";
  }
  // A part collapsed in the page (open in Markdown).
  void begin_details(const std::string& summary) {
    html_ += "<details><summary>" + escape(summary) + "</summary>\n";
  }
  void end_details() { html_ += "</details>\n"; }
  void paragraph(const std::string& text) {
    html_ += "<p>" + escape(text) + "</p>\n";
    md_ += text + "\n\n";
  }
  void table(const std::vector<std::string>& header, const Rows& rows) {
    html_ += "<table>\n<thead><tr>";
    for (const std::string& h : header) html_ += "<th>" + escape(h) + "</th>";
    html_ += "</tr></thead>\n<tbody>\n";
    md_ += "|";
    for (const std::string& h : header) md_ += " " + h + " |";
    md_ += "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) md_ += "---|";
    md_ += "\n";
    for (const auto& row : rows) {
      html_ += "<tr>";
      md_ += "|";
      for (const std::string& cell : row) {
        html_ += "<td>" + escape(cell) + "</td>";
        std::string flat = cell;
        std::replace(flat.begin(), flat.end(), '|', '/');
        std::replace(flat.begin(), flat.end(), '\n', ' ');
        md_ += " " + flat + " |";
      }
      html_ += "</tr>\n";
      md_ += "\n";
    }
    html_ += "</tbody>\n</table>\n";
    md_ += "\n";
  }
  void figure(const std::string& svg, const std::string& file, const std::string& caption) {
    html_ += "<figure>" + svg + "<figcaption>" + escape(caption) + "</figcaption></figure>\n";
    md_ += "![" + caption + "](" + file + ")\n\n";
    ++figures_;
  }
  void preformatted(const std::string& text) {
    html_ += "<pre>" + escape(text) + "</pre>\n";
    md_ += "```\n" + text + "\n```\n\n";
  }
  void note(const std::string& text) {
    html_ += "<p class=\"note\">" + escape(text) + "</p>\n";
    md_ += "> " + text + "\n\n";
  }
  const std::string& html() const { return html_; }
  const std::string& markdown() const { return md_; }
  int figures() const { return figures_; }

 private:
  std::string html_, md_;
  int figures_ = 0;
};

}  // namespace hst::report::detail
