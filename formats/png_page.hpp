#pragma once
/// The page every PNG of the formats starts with (private to plot_rods, plot_map, plot_3d).

#include <cstdio>
#include <stdexcept>
#include <string>

#include <plplot.h>

namespace kirchhoff::plot::detail {

/// Checks that `file` can be written, then starts PLplot's pngcairo device on it: `width` x
/// `height` pixels, a white background, cmap0 colour 15 (axes and text) black. End with plend().
inline void begin_png_page(const std::string& file, int width, int height) {
  if (std::FILE* probe = std::fopen(file.c_str(), "wb")) {
    std::fclose(probe);
  } else {
    throw std::runtime_error("plot: cannot write " + file);
  }
  plsstrm(0);
  plsdev("pngcairo");
  plsfnam(file.c_str());
  const std::string geometry = std::to_string(width) + "x" + std::to_string(height);
  plsetopt("geometry", geometry.c_str());
  plscolbg(255, 255, 255);
  plinit();
  plscol0(15, 0, 0, 0);
}

}  // namespace kirchhoff::plot::detail
