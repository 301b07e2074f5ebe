#pragma once
/// PNG plots of rod centrelines with PLplot (device pngcairo, headless), shared by the commands.

#include <string>
#include <vector>

namespace kirchhoff::plot {

/// One curve in the plane of the plot: x[i], y[i] in the units of the axis labels.
struct Curve {
  std::vector<double> x, y;
  std::string label;  ///< legend entry
  int colour = 0;     ///< PLplot cmap0 index; 0 = the next of the plot's cycle
  int style = 1;      ///< PLplot line style 1 (solid) to 8; 0: no line (its symbols only)
  int symbol = -1;    ///< PLplot plpoin symbol code drawn at every point as well (-1: the line only)
};

struct PlotOptions {
  std::string title;
  std::string x_label, y_label;
  int width = 800, height = 600;  ///< pixels
  bool equal_aspect = true;       ///< the same scale on both axes (true shapes)
  bool legend_outside = false;    ///< the legend right of the plot (for many curves) instead of inside it
  /// Logarithmic axes: the values (> 0; others are left out) are drawn as log10 with decade labels.
  bool log_x = false, log_y = false;
};

/// Draws the curves with a legend into `file` (PNG). Throws std::runtime_error if PLplot fails.
void plot_curves(const std::vector<Curve>& curves, const PlotOptions& options, const std::string& file);

}  // namespace kirchhoff::plot
