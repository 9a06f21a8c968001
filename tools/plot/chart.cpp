#include "tools/plot/chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "estimator/error.hpp"

namespace mrio::plot {

namespace {

cv::Scalar bgr(const Color& c) {
  return cv::Scalar(c[2], c[1], c[0]);
}

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, const Color& c = kBlack,
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, bgr(c), thickness, cv::LINE_AA);
}

int text_width(const std::string& s, double scale = 0.5) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, 1, &base).width;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

/// Vertical text (y labels), drawn rotated.
void vertical_text(cv::Mat& img, const std::string& s, cv::Point center) {
  const int w = text_width(s) + 4, h = 20;
  cv::Mat patch(h, w, img.type(), cv::Scalar(255, 255, 255));
  text(patch, s, cv::Point(2, 15));
  cv::Mat rot;
  cv::rotate(patch, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect r(center.x - rot.cols / 2, center.y - rot.rows / 2, rot.cols, rot.rows);
  if ((r & cv::Rect(0, 0, img.cols, img.rows)) == r) rot.copyTo(img(r));
}

void save_png(const std::string& path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw Error(path + ": cannot write PNG");
}

}  // namespace

Color palette(std::size_t k) {
  static const Color p[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
                            {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return p[k % 10];
}

std::vector<double> nice_ticks(double lo, double hi, int n) {
  if (!(hi > lo)) hi = lo + 1.0;
  const double raw = (hi - lo) / std::max(1, n);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) t.push_back(v);
  return t;
}

Chart::Chart(std::string title, std::string xlabel, std::string ylabel)
    : title_(std::move(title)), xlabel_(std::move(xlabel)), ylabel_(std::move(ylabel)) {}
Chart& Chart::add(Series s) {
  series_.push_back(std::move(s));
  return *this;
}
Chart& Chart::add(Segment s) {
  segments_.push_back(s);
  return *this;
}
Chart& Chart::equal_aspect(bool on) {
  equal_ = on;
  return *this;
}
Chart& Chart::x_range(double lo, double hi) {
  fixed_x_ = true, x0_ = lo, x1_ = hi;
  return *this;
}
Chart& Chart::y_range(double lo, double hi) {
  fixed_y_ = true, y0_ = lo, y1_ = hi;
  return *this;
}
Chart& Chart::subtitle(std::string t) {
  subtitle_ = std::move(t);
  return *this;
}

struct Chart::Impl {
  static void draw(const Chart& c, cv::Mat& img) {
    const int W = img.cols, H = img.rows;
    const int left = 80, right = 20, top = c.subtitle_.empty() ? 45 : 62, bottom = 55;
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    auto grow = [&](double x, double y) {
      if (!std::isfinite(x) || !std::isfinite(y)) return;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    };
    for (const auto& s : c.series_)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) grow(s.x[i], s.y[i]);
    for (const auto& g : c.segments_) grow(g.x0, g.y0), grow(g.x1, g.y1);
    if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (x1 - x0 < 1e-9) x0 -= 0.5, x1 += 0.5;
    if (y1 - y0 < 1e-9) y0 -= 0.5, y1 += 0.5;
    const double px = 0.04 * (x1 - x0), py = 0.06 * (y1 - y0);
    x0 -= px, x1 += px, y0 -= py, y1 += py;
    if (c.fixed_x_) x0 = c.x0_, x1 = c.x1_;
    if (c.fixed_y_) y0 = c.y0_, y1 = c.y1_;
    const int pw = W - left - right, ph = H - top - bottom;
    if (c.equal_) {  // grow the tighter axis so one metre is as long on both
      const double s = std::max((x1 - x0) / pw, (y1 - y0) / ph);
      const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
      x0 = cx - 0.5 * s * pw, x1 = cx + 0.5 * s * pw, y0 = cy - 0.5 * s * ph, y1 = cy + 0.5 * s * ph;
    }
    auto P = [&](double x, double y) {
      return cv::Point2d(left + (x - x0) / (x1 - x0) * pw, top + (y1 - y) / (y1 - y0) * ph);
    };
    // Grid and ticks.
    const auto xt = nice_ticks(x0, x1, 8), yt = nice_ticks(y0, y1, 6);
    const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
    for (double v : xt) {
      const auto a = P(v, y0);
      cv::line(img, cv::Point(a.x, top), cv::Point(a.x, top + ph), cv::Scalar(235, 235, 235), 1);
      const std::string l = tick_label(v, xs);
      text(img, l, cv::Point(static_cast<int>(a.x) - text_width(l, 0.45) / 2, top + ph + 18), 0.45);
    }
    for (double v : yt) {
      const auto a = P(x0, v);
      cv::line(img, cv::Point(left, a.y), cv::Point(left + pw, a.y), cv::Scalar(235, 235, 235), 1);
      const std::string l = tick_label(v, ys);
      text(img, l, cv::Point(left - 8 - text_width(l, 0.45), static_cast<int>(a.y) + 5), 0.45);
    }
    cv::rectangle(img, cv::Rect(left, top, pw, ph), cv::Scalar(0, 0, 0), 1);
    text(img, c.title_, cv::Point(left, 24), 0.6, kBlack, 1);
    if (!c.subtitle_.empty()) text(img, c.subtitle_, cv::Point(left, 46), 0.42, {90, 90, 90});
    text(img, c.xlabel_, cv::Point(left + pw / 2 - text_width(c.xlabel_) / 2, H - 14));
    vertical_text(img, c.ylabel_, cv::Point(16, top + ph / 2));
    // Data, clipped to the plot area.
    cv::Mat area = img(cv::Rect(left, top, pw, ph));
    auto Q = [&](double x, double y) {
      const auto p = P(x, y);
      return cv::Point(static_cast<int>(std::lround(p.x)) - left, static_cast<int>(std::lround(p.y)) - top);
    };
    for (const auto& s : c.series_) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      if (s.line) {
        std::vector<cv::Point> pts;
        auto flush = [&]() {
          if (pts.size() > 1) cv::polylines(area, pts, false, bgr(s.color), s.line_width, cv::LINE_AA);
          pts.clear();
        };
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
            flush();
            continue;
          }
          pts.push_back(Q(s.x[i], s.y[i]));
        }
        flush();
      }
      if (s.marker != Marker::kNone) {
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          const int r =
              std::max(1, static_cast<int>(std::lround(i < s.marker_size.size() ? s.marker_size[i] : s.marker_radius)));
          const cv::Point q = Q(s.x[i], s.y[i]);
          if (s.marker == Marker::kDot) cv::circle(area, q, r, bgr(s.color), cv::FILLED, cv::LINE_AA);
          if (s.marker == Marker::kCircle) cv::circle(area, q, r, bgr(s.color), 1, cv::LINE_AA);
          if (s.marker == Marker::kCross) {
            cv::line(area, q + cv::Point(-r, -r), q + cv::Point(r, r), bgr(s.color), 2, cv::LINE_AA);
            cv::line(area, q + cv::Point(-r, r), q + cv::Point(r, -r), bgr(s.color), 2, cv::LINE_AA);
          }
        }
      }
    }
    // Segments over the data (matches join points that nearly coincide).
    for (const auto& g : c.segments_) cv::line(area, Q(g.x0, g.y0), Q(g.x1, g.y1), bgr(g.color), g.width, cv::LINE_AA);
    // Legend, top right inside the plot.
    int row = 0, lw = 0;
    for (const auto& s : c.series_)
      if (!s.label.empty()) lw = std::max(lw, text_width(s.label, 0.45)), ++row;
    if (row > 0) {
      const cv::Rect box(left + pw - lw - 50, top + 8, lw + 42, 20 * row + 8);
      cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
      cv::rectangle(img, box, cv::Scalar(120, 120, 120), 1);
      int k = 0;
      for (const auto& s : c.series_) {
        if (s.label.empty()) continue;
        const cv::Point a(box.x + 8, box.y + 16 + 20 * k);
        if (s.line) cv::line(img, a + cv::Point(0, -4), a + cv::Point(20, -4), bgr(s.color), s.line_width, cv::LINE_AA);
        if (s.marker != Marker::kNone) cv::circle(img, a + cv::Point(10, -4), 4, bgr(s.color), cv::FILLED, cv::LINE_AA);
        text(img, s.label, a + cv::Point(28, 0), 0.45);
        ++k;
      }
    }
  }
};

void Chart::save(const std::string& path, int w, int h) const {
  save_stacked({this}, path, w, h);
}

void save_stacked(const std::vector<const Chart*>& charts, const std::string& path, int w, int h_each) {
  if (charts.empty()) throw Error(path + ": no chart to draw");
  cv::Mat img(h_each * static_cast<int>(charts.size()), w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t k = 0; k < charts.size(); ++k) {
    if (charts[k]->series_.empty() && charts[k]->segments_.empty())
      throw Error(path + ": chart '" + charts[k]->title_ + "' has no data");
    cv::Mat panel = img(cv::Rect(0, static_cast<int>(k) * h_each, w, h_each));
    Chart::Impl::draw(*charts[k], panel);
  }
  save_png(path, img);
}

void save_heatmap(const std::string& path, const std::string& title, const std::string& xlabel,
                  const std::vector<std::string>& x_ticks, const std::string& ylabel,
                  const std::vector<std::string>& y_ticks, const std::vector<std::vector<double>>& values,
                  const std::string& value_label) {
  if (values.size() != y_ticks.size() || values.empty()) throw Error(path + ": heatmap rows do not match the y ticks");
  for (const auto& r : values)
    if (r.size() != x_ticks.size()) throw Error(path + ": heatmap columns do not match the x ticks");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& r : values)
    for (double v : r)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (hi - lo < 1e-12) hi = lo + 1e-12;
  const int nx = static_cast<int>(x_ticks.size()), ny = static_cast<int>(y_ticks.size());
  const int left = 120, top = 50, cell_w = std::max(60, 640 / nx), cell_h = std::max(40, 420 / ny);
  const int W = left + nx * cell_w + 140, H = top + ny * cell_h + 70;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat lut(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut.at<std::uint8_t>(i) = static_cast<std::uint8_t>(i);
  cv::Mat colors;
  cv::applyColorMap(lut, colors, cv::COLORMAP_VIRIDIS);
  auto color_of = [&](double v) {
    const int i = std::clamp(static_cast<int>(std::lround(255 * (v - lo) / (hi - lo))), 0, 255);
    const cv::Vec3b c = colors.at<cv::Vec3b>(0, i);
    return std::pair{cv::Scalar(c[0], c[1], c[2]), i > 150};
  };
  for (int r = 0; r < ny; ++r) {
    for (int cidx = 0; cidx < nx; ++cidx) {
      const cv::Rect cell(left + cidx * cell_w, top + (ny - 1 - r) * cell_h, cell_w, cell_h);
      const double v = values[static_cast<std::size_t>(r)][static_cast<std::size_t>(cidx)];
      if (!std::isfinite(v)) {
        for (int d = -cell_h; d < cell_w; d += 8)
          cv::line(img, cv::Point(cell.x + d, cell.y + cell_h), cv::Point(cell.x + d + cell_h, cell.y),
                   cv::Scalar(200, 200, 200), 1);
        continue;
      }
      const auto [col, light] = color_of(v);
      cv::rectangle(img, cell, col, cv::FILLED);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", v);
      text(img, buf, cv::Point(cell.x + cell_w / 2 - text_width(buf, 0.45) / 2, cell.y + cell_h / 2 + 5), 0.45,
           light ? kBlack : Color{255, 255, 255});
    }
  }
  for (int cidx = 0; cidx < nx; ++cidx)
    text(img, x_ticks[static_cast<std::size_t>(cidx)],
         cv::Point(left + cidx * cell_w + cell_w / 2 - text_width(x_ticks[static_cast<std::size_t>(cidx)], 0.45) / 2,
                   top + ny * cell_h + 18),
         0.45);
  for (int r = 0; r < ny; ++r)
    text(img, y_ticks[static_cast<std::size_t>(r)],
         cv::Point(left - 8 - text_width(y_ticks[static_cast<std::size_t>(r)], 0.45),
                   top + (ny - 1 - r) * cell_h + cell_h / 2 + 5),
         0.45);
  text(img, title, cv::Point(left, 28), 0.6);
  text(img, xlabel, cv::Point(left + nx * cell_w / 2 - text_width(xlabel) / 2, H - 16));
  vertical_text(img, ylabel, cv::Point(16, top + ny * cell_h / 2));
  // Colour bar.
  const int bx = left + nx * cell_w + 30, bh = ny * cell_h;
  for (int i = 0; i < bh; ++i) {
    const cv::Vec3b c = colors.at<cv::Vec3b>(0, 255 - i * 255 / std::max(1, bh - 1));
    cv::line(img, cv::Point(bx, top + i), cv::Point(bx + 20, top + i), cv::Scalar(c[0], c[1], c[2]));
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", hi);
  text(img, buf, cv::Point(bx + 26, top + 10), 0.45);
  std::snprintf(buf, sizeof buf, "%.3g", lo);
  text(img, buf, cv::Point(bx + 26, top + bh), 0.45);
  vertical_text(img, value_label, cv::Point(bx + 90, top + bh / 2));
  save_png(path, img);
}

}  // namespace mrio::plot
