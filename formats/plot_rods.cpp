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

/// The curves as drawn: every value through on_axis.
std::vector<Curve> on_axes(const std::vector<Curve>& input, const PlotOptions& options) {
  std::vector<Curve> curves = input;
  for (Curve& c : curves) {
    for (double& v : c.x) v = on_axis(v, options.log_x);
    for (double& v : c.y) v = on_axis(v, options.log_y);
  }
  return curves;
}

/// The window of the plot, in axis values.
struct Window {
  double xmin, xmax, ymin, ymax;
};

/// The finite points' bounds with a margin of 8% (and a unit range around a single point), and
/// room for the legend on top when it sits inside. Throws std::runtime_error without a finite point.
Window window_of(const std::vector<Curve>& curves, const PlotOptions& options) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Curve& c : curves) {
    for (double v : c.x)
      if (std::isfinite(v)) xmin = std::min(xmin, v), xmax = std::max(xmax, v);
    for (double v : c.y)
      if (std::isfinite(v)) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
  }
  if (!(xmin <= xmax) || !(ymin <= ymax)) throw std::runtime_error("plot: no finite points to draw");
  const double dx = std::max(xmax - xmin, 1e-12), dy = std::max(ymax - ymin, 1e-12);
  xmin -= 0.08 * dx, xmax += 0.08 * dx;
  ymin -= 0.08 * dy, ymax += (options.legend_outside ? 0.08 : 0.30) * dy;
  return {xmin, xmax, ymin, ymax};
}

/// The axes, their box and labels on the page begun by begin_png_page.
void draw_axes(const Window& w, const PlotOptions& options) {
  plcol0(15);
  const PLINT log_axes = (options.log_x ? 10 : 0) + (options.log_y ? 20 : 0);
  if (options.legend_outside) {
    // The plot in the left part of the page, the legend beside it.
    pladv(0);
    if (options.equal_aspect) {
      plvpas(0.08, 0.55, 0.1, 0.9, (w.ymax - w.ymin) / (w.xmax - w.xmin));
    } else {
      plvpor(0.08, 0.55, 0.1, 0.9);
    }
    plwind(w.xmin, w.xmax, w.ymin, w.ymax);
    plbox(options.log_x ? "bcnstl" : "bcnst", 0.0, 0, options.log_y ? "bcnstvl" : "bcnstv", 0.0, 0);
  } else {
    plenv(w.xmin, w.xmax, w.ymin, w.ymax, options.equal_aspect ? 1 : 0, log_axes);
  }
  pllab(options.x_label.c_str(), options.y_label.c_str(), options.title.c_str());
}

/// The entries of pllegend, one per curve, in the arrays it takes. Symbols-only curves (style 0)
/// show their symbol: plpoin's codes as glyphs. The texts point into the curves' labels.
struct Legend {
  explicit Legend(std::size_t n)
      : opt(n, PL_LEGEND_LINE), line_colors(n), line_styles(n, 1), text_colors(n), symbol_colors(n),
        symbol_numbers(n, 1), line_widths(n, 2.0), symbol_scales(n, 1.0), text(n), symbols(n, "+") {}
  std::vector<PLINT> opt, line_colors, line_styles, text_colors, symbol_colors, symbol_numbers;
  std::vector<PLFLT> line_widths, symbol_scales;
  std::vector<const char*> text, symbols;
};

/// Draws curve i (its finite points: a left-out point does not break the line) and fills its
/// legend entry.
void draw_curve(const Curve& curve, std::size_t i, Legend& legend) {
  static const PLINT colors[] = {1, 3, 9, 8, 4, 10, 12, 13};  // red, green, blue, brown, ...
  const PLINT col = curve.colour > 0 ? curve.colour : colors[i % (sizeof colors / sizeof colors[0])];
  legend.line_colors[i] = col;
  legend.line_styles[i] = std::clamp(curve.style, 1, 8);
  legend.symbol_colors[i] = col;
  if (curve.style == 0) {
    legend.opt[i] = PL_LEGEND_SYMBOL;
    legend.symbols[i] = curve.symbol == 3 ? "*" : curve.symbol == 4 ? "o" : curve.symbol == 5 ? "x" : "+";
  }
  legend.text_colors[i] = 15;
  legend.text[i] = curve.label.c_str();
  plcol0(col);
  plwidth(2.0);
  pllsty(legend.line_styles[i]);
  std::vector<PLFLT> x, y;
  for (std::size_t k = 0; k < std::min(curve.x.size(), curve.y.size()); ++k)
    if (std::isfinite(curve.x[k]) && std::isfinite(curve.y[k])) x.push_back(curve.x[k]), y.push_back(curve.y[k]);
  if (curve.style != 0) plline(static_cast<PLINT>(x.size()), x.data(), y.data());
  if (curve.symbol >= 0) plpoin(static_cast<PLINT>(x.size()), x.data(), y.data(), curve.symbol);
}

/// The legend: top right inside the plot, or right of it (legend_outside).
void draw_legend(Legend& legend, const PlotOptions& options) {
  PLFLT legend_width = 0, legend_height = 0;
  plcol0(15);
  pllegend(&legend_width, &legend_height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           options.legend_outside ? PL_POSITION_RIGHT | PL_POSITION_OUTSIDE
                                  : PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE,
           0.02, options.legend_outside ? 0.0 : 0.02, 0.12, 0, 15, 1, 0, 0,
           static_cast<PLINT>(legend.opt.size()), legend.opt.data(), 1.0, 1.0, 2.0, 1.0, legend.text_colors.data(),
           legend.text.data(), nullptr, nullptr, nullptr, nullptr, legend.line_colors.data(),
           legend.line_styles.data(), legend.line_widths.data(), legend.symbol_colors.data(),
           legend.symbol_scales.data(), legend.symbol_numbers.data(), legend.symbols.data());
}

}  // namespace

void plot_curves(const std::vector<Curve>& input, const PlotOptions& options, const std::string& file) {
  const std::vector<Curve> curves = on_axes(input, options);
  const Window window = window_of(curves, options);
  detail::begin_png_page(file, options.width, options.height);
  draw_axes(window, options);
  Legend legend(curves.size());
  for (std::size_t i = 0; i < curves.size(); ++i) draw_curve(curves[i], i, legend);
  plwidth(1.0);
  pllsty(1);
  if (!curves.empty()) draw_legend(legend, options);
  plend();
}

}  // namespace kirchhoff::plot
