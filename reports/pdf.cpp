// The report as PDF for a design review: headless Chromium prints a copy of
// the page whose collapsed parts (<details>) are open, so that the PDF holds
// every table the page does.
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "reports/report_page.hpp"

namespace hst::report::detail {
namespace fs = std::filesystem;

namespace {

// A shell word: single-quoted, inner quotes closed and escaped.
std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

}  // namespace

void print_pdf(const fs::path& html, const fs::path& print_copy, const fs::path& pdf) {
  std::ifstream in(html, std::ios::binary);
  std::stringstream page;
  page << in.rdbuf();
  std::string text = page.str();
  for (std::size_t at = 0; (at = text.find("<details>", at)) != std::string::npos;) {
    text.replace(at, 9, "<details open>");
  }
  write_text_file(print_copy, text);
  const fs::path log = print_copy.string() + ".log";
  fs::remove(pdf);
  const std::string command =
      "timeout 300 chromium --headless --no-sandbox --disable-gpu --no-pdf-header-footer "
      "--print-to-pdf=" +
      shell_quoted(fs::absolute(pdf).string()) + " " +
      shell_quoted("file://" + fs::absolute(print_copy).string()) + " >" +
      shell_quoted(log.string()) + " 2>&1";
  if (std::system(command.c_str()) != 0 || !fs::exists(pdf) || fs::file_size(pdf) == 0) {
    std::ifstream chromium_log(log);
    std::stringstream said;
    said << chromium_log.rdbuf();
    throw std::runtime_error("chromium could not print " + pdf.string() + ": " +
                             said.str().substr(0, 2000));
  }
}

}  // namespace hst::report::detail
