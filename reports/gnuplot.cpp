#include "reports/gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "reports/format.hpp"

namespace hst::report {

namespace fs = std::filesystem;

namespace {

std::string data_block_text(const DataBlock& block) {
  std::ostringstream out;
  out.precision(9);
  out << "$" << block.name << " << EOD\n";
  const std::size_t rows = block.columns.empty() ? 0 : block.columns.front().size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < block.columns.size(); ++c) {
      const double v = block.columns[c][i];
      out << (c ? " " : "");
      if (std::isfinite(v)) {
        out << v;
      } else {
        out << "?";
      }
    }
    out << "\n";
  }
  out << "EOD\n";
  return out.str();
}

}  // namespace

PlotScript::PlotScript(std::initializer_list<std::string_view> settings) {
  set("termoption noenhanced");
  for (const std::string_view setting : settings) set(setting);
}

PlotScript& PlotScript::set(std::string_view setting) {
  text_.append("set ").append(setting).append("\n");
  return *this;
}

PlotScript& PlotScript::line(std::string_view command) {
  text_.append(command).append("\n");
  return *this;
}

PlotScript& PlotScript::data(const DataBlock& block) {
  text_ += data_block_text(block);
  return *this;
}

PlotScript& PlotScript::plot(const std::vector<std::string>& items) {
  return line("plot " + detail::plot_list(items));
}

std::string gnuplot_name(std::string text) {
  std::replace(text.begin(), text.end(), '-', '_');
  return text;
}

std::string gnuplot_quote(const std::string& text) {
  std::string quoted = "'";
  for (char ch : text) quoted += ch == '\'' ? std::string("''") : std::string(1, ch);
  return quoted + "'";
}

std::string render_svg(const fs::path& folder, const std::string& name, const std::string& script,
                       int width, int height) {
  fs::create_directories(folder);
  const fs::path script_file = folder / (name + ".gp");
  const fs::path svg_file = folder / (name + ".svg");
  const fs::path log_file = folder / (name + ".log");
  {
    std::ofstream out(script_file);
    out << "set terminal svg size " << width << "," << height
        << " dynamic enhanced font 'Helvetica,12' background rgb 'white'\n"
        << "set output " << gnuplot_quote(svg_file.string()) << "\n"
        << "set datafile missing '?'\n"
        << script;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + script_file.string());
  }
  const std::string command =
      "gnuplot " + gnuplot_quote(script_file.string()) + " 2>" + gnuplot_quote(log_file.string());
  const int status = std::system(command.c_str());
  std::ifstream log(log_file);
  const std::string messages{std::istreambuf_iterator<char>(log), {}};
  if (status != 0) {
    throw std::runtime_error("gnuplot failed on " + script_file.string() +
                             (messages.empty() ? " (is gnuplot installed?)" : ": " + messages));
  }
  fs::remove(log_file);
  std::ifstream in(svg_file);
  std::string svg{std::istreambuf_iterator<char>(in), {}};
  const auto start = svg.find("<svg");
  if (start == std::string::npos) throw std::runtime_error(svg_file.string() + ": no SVG written");
  return svg.substr(start);
}

namespace detail {

// A key entry shown as written, also where enhanced text is on (the log
// axes' 10^{n} labels): names hold underscores.
std::string title(const std::string& text) {
  return " title " + gnuplot_quote(text) + " noenhanced";
}

// Series k's line: 16 distinct colours (Okabe-Ito, then Tol's), and a dash
// pattern that changes every four series, so that neighbours differ twice.
std::string series_colour(std::size_t k) {
  static constexpr const char* kColours[] = {
      "#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#000000", "#999933",
      "#882255", "#44AA99", "#117733", "#AA4499", "#332288", "#DDCC77", "#661100", "#6699CC"};
  return std::string(" lc rgb '") + kColours[k % 16] + "'";
}
std::string series_style(std::size_t k) {
  return series_colour(k) + " dt " + std::to_string(1 + (k / 4) % 4);
}

std::string plot_list(const std::vector<std::string>& items) { return join(items, ", \\\n     "); }

}  // namespace detail

}  // namespace hst::report
