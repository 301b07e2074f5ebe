// PLplot glue for plot_map.hpp.
#include "formats/plot_map.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include <plplot.h>

#include "png_page.hpp"

namespace kirchhoff::plot {

namespace {

/// Distinct colours for categories 0, 1, ... (repeating after 12).
constexpr std::array<std::array<int, 3>, 12> kPalette{{{230, 25, 75},
                                                       {60, 180, 75},
                                                       {0, 130, 200},
                                                       {245, 130, 48},
                                                       {145, 30, 180},
                                                       {70, 240, 240},
                                                       {240, 50, 230},
                                                       {210, 245, 60},
                                                       {250, 190, 212},
                                                       {0, 128, 128},
                                                       {170, 110, 40},
                                                       {128, 128, 0}}};
constexpr PLINT kCellColour = 14;  // cmap0 entry rewritten for each cell
constexpr PLINT kInk = 15;         // axes and text

}  // namespace

void plot_cell_map(const CellMap& map, const std::string& file) {
  const std::size_t cells = static_cast<std::size_t>(map.columns) * static_cast<std::size_t>(map.rows);
  if (map.columns < 1 || map.rows < 1 || map.category.size() != cells || map.shade.size() != cells)
    throw std::runtime_error("plot: malformed cell map");
  // Cell edges: half a cell beyond the first and last centres.
  const double dx = map.columns > 1 ? (map.x_range[1] - map.x_range[0]) / (map.columns - 1) : 1.0;
  const double dy = map.rows > 1 ? (map.y_range[1] - map.y_range[0]) / (map.rows - 1) : 1.0;
  const double x0 = map.x_range[0] - dx / 2, x1 = map.x_range[0] + dx * (map.columns - 0.5);
  const double y0 = map.y_range[0] - dy / 2, y1 = map.y_range[0] + dy * (map.rows - 0.5);

  detail::begin_png_page(file, map.width, map.height);
  for (std::size_t c = 0; c < kPalette.size(); ++c)
    plscol0(static_cast<PLINT>(c + 1), kPalette[c][0], kPalette[c][1], kPalette[c][2]);
  pladv(0);
  plvpor(0.08, 0.56, 0.1, 0.9);
  plwind(std::min(x0, x1), std::max(x0, x1), std::min(y0, y1), std::max(y0, y1));
  for (int i = 0; i < map.columns; ++i)
    for (int j = 0; j < map.rows; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * static_cast<std::size_t>(map.rows) + j;
      const int category = map.category[k];
      const double shade = std::clamp(map.shade[k], 0.0, 1.0);
      if (category < 0) {
        plscol0(kCellColour, 0, 0, 0);
      } else {
        const auto& rgb = kPalette[static_cast<std::size_t>(category) % kPalette.size()];
        plscol0(kCellColour, static_cast<PLINT>(rgb[0] * shade), static_cast<PLINT>(rgb[1] * shade),
                static_cast<PLINT>(rgb[2] * shade));
      }
      plcol0(kCellColour);
      PLFLT xs[4] = {x0 + dx * i, x0 + dx * (i + 1), x0 + dx * (i + 1), x0 + dx * i};
      PLFLT ys[4] = {y0 + dy * j, y0 + dy * j, y0 + dy * (j + 1), y0 + dy * (j + 1)};
      plfill(4, xs, ys);
    }
  plcol0(kInk);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  pllab(map.x_label.c_str(), map.y_label.c_str(), map.title.c_str());

  // Legend: one box per category, and black for "no convergence".
  std::vector<std::string> entries = map.legend;
  entries.push_back("none (not converged)");
  const std::size_t n = entries.size();
  std::vector<PLINT> opt(n, PL_LEGEND_COLOR_BOX), box_colours(n), box_patterns(n, 0), text_colours(n, kInk);
  std::vector<PLFLT> box_scales(n, 0.8), box_widths(n, 1.0);
  std::vector<const char*> text(n);
  for (std::size_t c = 0; c < n; ++c) {
    box_colours[c] = c + 1 < n ? static_cast<PLINT>(c % kPalette.size() + 1) : kCellColour;
    text[c] = entries[c].c_str();
  }
  plscol0(kCellColour, 0, 0, 0);
  PLFLT legend_width = 0, legend_height = 0;
  pllegend(&legend_width, &legend_height, PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE, 0.02, 0.0,
           0.05, 0, kInk, 1, 0, 0, static_cast<PLINT>(n), opt.data(), 0.8, 0.75, 1.5, 1.0, text_colours.data(),
           text.data(), box_colours.data(), box_patterns.data(), box_scales.data(), box_widths.data(), nullptr,
           nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  plend();
}

}  // namespace kirchhoff::plot
