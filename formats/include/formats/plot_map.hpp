#pragma once
/// A PNG map of cells coloured by category (PLplot pngcairo): basins of convergence.

#include <array>
#include <string>
#include <vector>

namespace kirchhoff::plot {

struct CellMap {
  int columns = 0, rows = 0;            ///< cells along x and along y
  std::array<double, 2> x_range{}, y_range{};  ///< centres of the first and last cells
  /// Per cell, index = column * rows + row: its category (-1 = none, drawn black) and a shade in
  /// [0, 1] that scales the category's colour (1 = full colour).
  std::vector<int> category;
  std::vector<double> shade;
  std::vector<std::string> legend;  ///< one entry per category 0, 1, ...
  std::string title, x_label, y_label;
  int width = 900, height = 700;  ///< pixels
};

/// Draws the map with axes and a legend into `file` (PNG). Throws std::runtime_error if the file
/// cannot be written or the map is malformed.
void plot_cell_map(const CellMap& map, const std::string& file);

}  // namespace kirchhoff::plot
