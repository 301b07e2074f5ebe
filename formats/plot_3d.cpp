// PLplot glue for plot_3d.hpp.
#include "formats/plot_3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <plplot.h>

#include "png_page.hpp"

namespace kirchhoff::plot {

namespace {

using Point = std::array<double, 3>;

Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Point& a) { return std::hypot(a[0], a[1], a[2]); }

void line3(const Point& a, const Point& b) {
  PLFLT x[2] = {a[0], b[0]}, y[2] = {a[1], b[1]}, z[2] = {a[2], b[2]};
  plline3(2, x, y, z);
}

/// The shaft and a four-line head (a quarter of the length, in two perpendicular planes).
void draw_arrow(const Arrow3& arrow) {
  const Point d = minus(arrow.to, arrow.from);
  const double length = norm(d);
  if (!(length > 0)) return;
  line3(arrow.from, arrow.to);
  const Point axis = std::abs(d[0]) < 0.9 * length ? Point{1, 0, 0} : Point{0, 1, 0};
  Point p = cross(d, axis);
  const double np = norm(p);
  for (double& c : p) c *= 0.1 * length / np;
  Point q = cross(d, p);
  const double nq = norm(q);
  for (double& c : q) c *= 0.1 * length / nq;
  for (const Point& side : {p, q})
    for (double sign : {-1.0, 1.0}) {
      Point base;
      for (int k = 0; k < 3; ++k) base[k] = arrow.to[k] - 0.25 * d[k] + sign * side[k];
      line3(arrow.to, base);
    }
}

}  // namespace

void plot_3d(const std::vector<Curve3>& curves, const std::vector<Arrow3>& arrows, const View3dOptions& options,
             const std::string& file) {
  Point low, high;
  low.fill(std::numeric_limits<double>::infinity());
  high.fill(-std::numeric_limits<double>::infinity());
  const auto include = [&](double x, double y, double z) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return;
    const Point p{x, y, z};
    for (int k = 0; k < 3; ++k) low[k] = std::min(low[k], p[k]), high[k] = std::max(high[k], p[k]);
  };
  for (const Curve3& c : curves)
    for (std::size_t i = 0; i < c.x.size() && i < c.y.size() && i < c.z.size(); ++i) include(c.x[i], c.y[i], c.z[i]);
  for (const Arrow3& a : arrows) include(a.from[0], a.from[1], a.from[2]), include(a.to[0], a.to[1], a.to[2]);
  if (!(low[0] <= high[0])) throw std::runtime_error("plot: no finite points to draw");
  // One scale on the three axes: a cube around the centre, 5% beyond the largest extent.
  double half = 0;
  for (int k = 0; k < 3; ++k) half = std::max(half, (high[k] - low[k]) / 2);
  half = 1.05 * std::max(half, 1e-12);
  Point centre;
  for (int k = 0; k < 3; ++k) centre[k] = (low[k] + high[k]) / 2;

  detail::begin_png_page(file, options.width, options.height);
  pladv(0);
  plvpor(0.02, 0.98, 0.02, 0.92);
  plwind(-0.95, 0.95, -0.4, 1.2 + 0.06 * static_cast<double>(options.legend.size()));
  plcol0(kInk);
  plw3d(1.0, 1.0, 1.0, centre[0] - half, centre[0] + half, centre[1] - half, centre[1] + half, centre[2] - half,
        centre[2] + half, options.altitude, options.azimuth);
  plbox3("bnstu", options.x_label.c_str(), 0.0, 0, "bnstu", options.y_label.c_str(), 0.0, 0, "bcdmnstuv",
         options.z_label.c_str(), 0.0, 0);
  plmtex("t", 1.0, 0.5, 0.5, options.title.c_str());

  for (const Curve3& c : curves) {
    const std::size_t n = std::min({c.x.size(), c.y.size(), c.z.size()});
    if (n == 0) continue;
    plcol0(c.colour);
    plwidth(c.width);
    std::vector<PLFLT> x(c.x.begin(), c.x.begin() + static_cast<std::ptrdiff_t>(n)),
        y(c.y.begin(), c.y.begin() + static_cast<std::ptrdiff_t>(n)),
        z(c.z.begin(), c.z.begin() + static_cast<std::ptrdiff_t>(n));
    plline3(static_cast<PLINT>(n), x.data(), y.data(), z.data());
  }
  plwidth(2.0);
  for (const Arrow3& a : arrows) {
    plcol0(a.colour);
    draw_arrow(a);
    plschr(0.0, 1.4);
    if (!a.label.empty()) plptex3(a.to[0], a.to[1], a.to[2], 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, a.label.c_str());
  }
  plschr(0.0, 1.0);
  plwidth(1.0);
  // The legend: one line per entry under the title, in its colour.
  for (std::size_t i = 0; i < options.legend.size(); ++i) {
    plcol0(options.legend[i].colour);
    plmtex("t", -1.5 - 1.4 * static_cast<double>(i), 0.02, 0.0, options.legend[i].text.c_str());
  }
  plend();
}

}  // namespace kirchhoff::plot
