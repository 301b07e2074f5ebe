// PLplot glue for plot_rods.hpp.
#include "formats/plot_rods.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <plplot.h>

#include "png_page.hpp"

namespace kirchhoff::plot {

namespace {

/// v as drawn on an axis: log10(v) on a logarithmic axis (NaN for v <= 0, which is left out).
double on_axis(double v, bool logarithmic) {
  if (!logarithmic) return v;
  return v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void plot_curves(const std::vector<Curve>& input, const PlotOptions& options, const std::string& file) {
  std::vector<Curve> curves = input;
  for (Curve& c : curves) {
    for (double& v : c.x) v = on_axis(v, options.log_x);
    for (double& v : c.y) v = on_axis(v, options.log_y);
  }
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Curve& c : curves) {
    for (double v : c.x)
      if (std::isfinite(v)) xmin = std::min(xmin, v), xmax = std::max(xmax, v);
    for (double v : c.y)
      if (std::isfinite(v)) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
  }
  if (!(xmin <= xmax) || !(ymin <= ymax)) throw std::runtime_error("plot: no finite points to draw");
  // A margin of 8% (and a unit range around a single point); room for the legend on top.
  const double dx = std::max(xmax - xmin, 1e-12), dy = std::max(ymax - ymin, 1e-12);
  xmin -= 0.08 * dx, xmax += 0.08 * dx;
  ymin -= 0.08 * dy, ymax += (options.legend_outside ? 0.08 : 0.30) * dy;

  detail::begin_png_page(file, options.width, options.height);
  plcol0(15);
  const PLINT log_axes = (options.log_x ? 10 : 0) + (options.log_y ? 20 : 0);
  if (options.legend_outside) {
    // The plot in the left part of the page, the legend beside it.
    pladv(0);
    if (options.equal_aspect) {
      plvpas(0.08, 0.55, 0.1, 0.9, (ymax - ymin) / (xmax - xmin));
    } else {
      plvpor(0.08, 0.55, 0.1, 0.9);
    }
    plwind(xmin, xmax, ymin, ymax);
    plbox(options.log_x ? "bcnstl" : "bcnst", 0.0, 0, options.log_y ? "bcnstvl" : "bcnstv", 0.0, 0);
  } else {
    plenv(xmin, xmax, ymin, ymax, options.equal_aspect ? 1 : 0, log_axes);
  }
  pllab(options.x_label.c_str(), options.y_label.c_str(), options.title.c_str());

  static const PLINT colors[] = {1, 3, 9, 8, 4, 10, 12, 13};  // red, green, blue, brown, ...
  const std::size_t n = curves.size();
  std::vector<PLINT> opt(n, PL_LEGEND_LINE), line_colors(n), line_styles(n, 1), text_colors(n);
  std::vector<PLFLT> line_widths(n, 2.0);
  std::vector<const char*> text(n);
  // Symbols-only curves (style 0) show their symbol in the legend: plpoin's codes as glyphs.
  std::vector<PLINT> symbol_colors(n), symbol_numbers(n, 1);
  std::vector<PLFLT> symbol_scales(n, 1.0);
  std::vector<const char*> symbols(n, "+");
  for (std::size_t i = 0; i < n; ++i) {
    const PLINT col = curves[i].colour > 0 ? curves[i].colour : colors[i % (sizeof colors / sizeof colors[0])];
    line_colors[i] = col;
    line_styles[i] = std::clamp(curves[i].style, 1, 8);
    symbol_colors[i] = col;
    if (curves[i].style == 0) {
      opt[i] = PL_LEGEND_SYMBOL;
      symbols[i] = curves[i].symbol == 3 ? "*" : curves[i].symbol == 4 ? "o" : curves[i].symbol == 5 ? "x" : "+";
    }
    text_colors[i] = 15;
    text[i] = curves[i].label.c_str();
    plcol0(col);
    plwidth(2.0);
    pllsty(line_styles[i]);
    std::vector<PLFLT> x, y;  // the finite points (a left-out point does not break the line)
    for (std::size_t k = 0; k < std::min(curves[i].x.size(), curves[i].y.size()); ++k)
      if (std::isfinite(curves[i].x[k]) && std::isfinite(curves[i].y[k]))
        x.push_back(curves[i].x[k]), y.push_back(curves[i].y[k]);
    if (curves[i].style != 0) plline(static_cast<PLINT>(x.size()), x.data(), y.data());
    if (curves[i].symbol >= 0) plpoin(static_cast<PLINT>(x.size()), x.data(), y.data(), curves[i].symbol);
  }
  plwidth(1.0);
  pllsty(1);
  if (n > 0) {
    PLFLT legend_width = 0, legend_height = 0;
    plcol0(15);
    pllegend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             options.legend_outside ? PL_POSITION_RIGHT | PL_POSITION_OUTSIDE
                                    : PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE,
             0.02, options.legend_outside ? 0.0 : 0.02, 0.12, 0, 15, 1, 0, 0,
             static_cast<PLINT>(n), opt.data(), 1.0, 1.0, 2.0, 1.0, text_colors.data(), text.data(), nullptr,
             nullptr, nullptr, nullptr, line_colors.data(), line_styles.data(), line_widths.data(), symbol_colors.data(),
             symbol_scales.data(), symbol_numbers.data(), symbols.data());
  }
  plend();
}

}  // namespace kirchhoff::plot
