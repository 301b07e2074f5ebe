#pragma once
/// PNG views of rods in 3D with PLplot (device pngcairo, headless): centrelines as polylines in
/// a box with axes, arrows (frames, loads) with labels. The three axes share one scale.

#include <array>
#include <string>
#include <vector>

namespace kirchhoff::plot {

/// PLplot cmap0 colours the 3D views use (the background is white, kInk black).
enum Colour : int { kRed = 1, kGreen = 3, kBrown = 8, kBlue = 9, kMagenta = 13, kInk = 15 };

struct Curve3 {
  std::vector<double> x, y, z;  ///< points, in the units of the axis labels
  int colour = kBlue;
  double width = 1.5;
};

/// An arrow from `from` to `to` with a label at its tip.
struct Arrow3 {
  std::array<double, 3> from{}, to{};
  int colour = kRed;
  std::string label;
};

struct LegendEntry {
  std::string text;
  int colour = kInk;
};

struct View3dOptions {
  std::string title;
  std::string x_label = "x", y_label = "y", z_label = "z";
  int width = 900, height = 800;           ///< pixels
  double altitude = 25, azimuth = -60;     ///< viewing angles, degrees
  std::vector<LegendEntry> legend;         ///< lines in the top-left corner
};

/// Draws the curves and arrows into `file` (PNG). The box holds every finite point of both.
/// Throws std::runtime_error when there is nothing finite to draw or the file cannot be written.
void plot_3d(const std::vector<Curve3>& curves, const std::vector<Arrow3>& arrows, const View3dOptions& options,
             const std::string& file);

}  // namespace kirchhoff::plot
