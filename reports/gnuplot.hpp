// Figures through gnuplot: a generated script (data inlined as data blocks)
// is kept next to the report, so a figure can be regenerated or restyled,
// and gnuplot's SVG is what the page inlines.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace hst::report {

// A named gnuplot data block ($name << EOD ... EOD) of numeric columns;
// non-finite values are written as "?" and set as missing.
struct DataBlock {
  std::string name;
  std::vector<std::vector<double>> columns;
};

// A figure's gnuplot script, built in order: the settings every figure
// shares (no enhanced text: names hold underscores), the figure's own,
// its data blocks and its plot commands.
class PlotScript {
 public:
  // "set termoption noenhanced", then "set <setting>" for each.
  explicit PlotScript(std::initializer_list<std::string_view> settings = {});

  PlotScript& set(std::string_view setting);   // "set <setting>"
  PlotScript& line(std::string_view command);  // any command, as it is
  PlotScript& data(const DataBlock& block);
  // "plot <items>", one item per line.
  PlotScript& plot(const std::vector<std::string>& items);

  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// `text` as a gnuplot variable name (data blocks): '-' becomes '_'.
std::string gnuplot_name(std::string text);

// Gnuplot's string literal for `text` (single-quoted, quotes doubled).
std::string gnuplot_quote(const std::string& text);

// Writes `<name>.gp` into `folder`, runs gnuplot on it to make `<name>.svg`
// and returns the SVG element (without the XML prologue). The script gets a
// terminal and output line prepended. Throws std::runtime_error with
// gnuplot's message if it fails.
std::string render_svg(const std::filesystem::path& folder, const std::string& name,
                       const std::string& script, int width, int height);

namespace detail {

// A key entry shown as written, also where enhanced text is on.
std::string title(const std::string& text);
// Series k's colour (16 distinct), and its colour with a dash pattern.
std::string series_colour(std::size_t k);
std::string series_style(std::size_t k);
std::string plot_list(const std::vector<std::string>& items);

}  // namespace detail

}  // namespace hst::report
