// Charts drawn with cairo: the same drawing onto a PNG image, an SVG or a PDF surface (chosen by the file's
// extension), with a real font (DejaVu Sans, Debian's fonts-dejavu-core) and antialiased vector strokes.
#include "tools/plot/chart.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "estimator/error.hpp"

namespace mrio::plot {

namespace {

constexpr const char* kFontFamily = "DejaVu Sans";
constexpr double kTick = 11.0, kLabel = 12.5, kTitle = 15.0, kNote = 10.5;  // font sizes [px]

enum class Format { kPng, kSvg, kPdf };

Format format_of(const std::string& path) {
  auto ends = [&](const char* e) {
    const std::string s(e);
    return path.size() > s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".png")) return Format::kPng;
  if (ends(".svg")) return Format::kSvg;
  if (ends(".pdf")) return Format::kPdf;
  throw Error(path + ": unknown figure format (the name must end in .png, .svg or .pdf)");
}

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
}

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s, double size) {
  set_font(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

/// Text with its baseline starting at (x, y).
void text(cairo_t* cr, const std::string& s, double x, double y, double size = kLabel, const Color& c = kBlack,
          bool bold = false) {
  set_font(cr, size, bold);
  set_color(cr, c);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

/// Text centred on (cx, cy), reading bottom to top (y labels).
void vertical_text(cairo_t* cr, const std::string& s, double cx, double cy, double size = kLabel) {
  const double w = text_width(cr, s, size);
  cairo_save(cr);
  cairo_translate(cr, cx, cy);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, s, -w / 2, size / 3, size);
  cairo_restore(cr);
}

void line(cairo_t* cr, double x0, double y0, double x1, double y1, const Color& c, double width) {
  set_color(cr, c);
  cairo_set_line_width(cr, width);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
}

void rectangle(cairo_t* cr, double x, double y, double w, double h, const Color& c, double stroke_width) {
  set_color(cr, c);
  cairo_rectangle(cr, x, y, w, h);
  if (stroke_width > 0) {
    cairo_set_line_width(cr, stroke_width);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

void marker(cairo_t* cr, Marker m, double x, double y, double r, const Color& c) {
  cairo_new_path(cr);  // an arc would otherwise join the current point (the end of the last text)
  set_color(cr, c);
  switch (m) {
    case Marker::kNone:
      return;
    case Marker::kDot:
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      cairo_fill(cr);
      return;
    case Marker::kCircle:
      cairo_set_line_width(cr, 1.2);
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      cairo_stroke(cr);
      return;
    case Marker::kCross:
      line(cr, x - r, y - r, x + r, y + r, c, 2);
      line(cr, x - r, y + r, x + r, y - r, c, 2);
      return;
  }
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

/// Draws onto a w x h surface of the path's format (pixels for PNG, points for SVG and PDF) on white, and
/// writes the file. Throws Error naming the path when cairo cannot.
void draw_file(const std::string& path, int w, int h, const std::function<void(cairo_t*)>& draw) {
  const Format f = format_of(path);
  cairo_surface_t* surface = nullptr;
  switch (f) {
    case Format::kPng:
      surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
      break;
    case Format::kSvg:
      surface = cairo_svg_surface_create(path.c_str(), w, h);
      break;
    case Format::kPdf:
      surface = cairo_pdf_surface_create(path.c_str(), w, h);
      break;
  }
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  draw(cr);
  cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  if (status == CAIRO_STATUS_SUCCESS && f == Format::kPng) status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_finish(surface);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) throw Error(path + ": cannot write the figure: " + cairo_status_to_string(status));
}

// viridis (matplotlib's), sampled at 9 points and interpolated linearly between them.
constexpr std::array<Color, 9> kViridis = {{{68, 1, 84},
                                            {71, 44, 122},
                                            {59, 81, 139},
                                            {44, 113, 142},
                                            {33, 144, 141},
                                            {39, 173, 129},
                                            {92, 200, 99},
                                            {170, 220, 50},
                                            {253, 231, 37}}};

Color viridis(double u) {
  u = std::clamp(u, 0.0, 1.0) * (kViridis.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(u), kViridis.size() - 2);
  const double f = u - static_cast<double>(i);
  Color c;
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(std::lround((1 - f) * kViridis[i][k] + f * kViridis[i + 1][k]));
  return c;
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

std::vector<std::string> figure_paths(const std::string& base) {
  return {base + ".png", base + ".svg", base + ".pdf"};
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
  /// Draws the chart into the W x H box at the current origin.
  static void draw(const Chart& c, cairo_t* cr, double W, double H) {
    const double left = 80, right = 20, top = c.subtitle_.empty() ? 45 : 62, bottom = 55;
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
    const double pw = W - left - right, ph = H - top - bottom;
    if (c.equal_) {  // grow the tighter axis so one metre is as long on both
      const double s = std::max((x1 - x0) / pw, (y1 - y0) / ph);
      const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
      x0 = cx - 0.5 * s * pw, x1 = cx + 0.5 * s * pw, y0 = cy - 0.5 * s * ph, y1 = cy + 0.5 * s * ph;
    }
    auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
    auto Y = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
    // Grid and ticks.
    const auto xt = nice_ticks(x0, x1, 8), yt = nice_ticks(y0, y1, 6);
    const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
    for (double v : xt) {
      line(cr, X(v), top, X(v), top + ph, {232, 232, 232}, 1);
      const std::string l = tick_label(v, xs);
      text(cr, l, X(v) - text_width(cr, l, kTick) / 2, top + ph + 17, kTick);
    }
    for (double v : yt) {
      line(cr, left, Y(v), left + pw, Y(v), {232, 232, 232}, 1);
      const std::string l = tick_label(v, ys);
      text(cr, l, left - 7 - text_width(cr, l, kTick), Y(v) + 4, kTick);
    }
    rectangle(cr, left, top, pw, ph, kBlack, 1);
    text(cr, c.title_, left, 24, kTitle, kBlack, true);
    if (!c.subtitle_.empty()) text(cr, c.subtitle_, left, 45, kNote, {90, 90, 90});
    text(cr, c.xlabel_, left + pw / 2 - text_width(cr, c.xlabel_, kLabel) / 2, H - 14);
    vertical_text(cr, c.ylabel_, 18, top + ph / 2);
    // Data, clipped to the plot area.
    cairo_save(cr);
    cairo_rectangle(cr, left, top, pw, ph);
    cairo_clip(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (const auto& s : c.series_) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      if (s.line) {
        set_color(cr, s.color);
        cairo_set_line_width(cr, s.line_width);
        bool open = false;
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
            open = false;  // a gap
            continue;
          }
          if (open) {
            cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
          } else {
            cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
            open = true;
          }
        }
        cairo_stroke(cr);
      }
      if (s.marker != Marker::kNone) {
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          const double r = std::max(1.0, i < s.marker_size.size() ? s.marker_size[i] : s.marker_radius);
          marker(cr, s.marker, X(s.x[i]), Y(s.y[i]), r, s.color);
        }
      }
    }
    // Segments over the data (matches join points that nearly coincide).
    for (const auto& g : c.segments_) line(cr, X(g.x0), Y(g.y0), X(g.x1), Y(g.y1), g.color, g.width);
    cairo_restore(cr);
    // Legend, top right inside the plot: each entry drawn as its series is (line, marker or both).
    double lw = 0;
    int rows = 0;
    for (const auto& s : c.series_)
      if (!s.label.empty()) lw = std::max(lw, text_width(cr, s.label, kTick)), ++rows;
    if (rows > 0) {
      const double bx = left + pw - lw - 56, by = top + 8, bw = lw + 48, bh = 19.0 * rows + 8;
      rectangle(cr, bx, by, bw, bh, {255, 255, 255}, 0);
      rectangle(cr, bx, by, bw, bh, {120, 120, 120}, 1);
      int k = 0;
      for (const auto& s : c.series_) {
        if (s.label.empty()) continue;
        const double ax = bx + 8, ay = by + 17 + 19.0 * k;
        if (s.line) line(cr, ax, ay - 4, ax + 22, ay - 4, s.color, s.line_width);
        if (s.marker != Marker::kNone) marker(cr, s.marker, ax + 11, ay - 4, 4, s.color);
        text(cr, s.label, ax + 30, ay, kTick);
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
  for (const Chart* c : charts)
    if (c->series_.empty() && c->segments_.empty()) throw Error(path + ": chart '" + c->title_ + "' has no data");
  draw_file(path, w, h_each * static_cast<int>(charts.size()), [&](cairo_t* cr) {
    for (std::size_t k = 0; k < charts.size(); ++k) {
      cairo_save(cr);
      cairo_translate(cr, 0, static_cast<double>(k) * h_each);
      Chart::Impl::draw(*charts[k], cr, w, h_each);
      cairo_restore(cr);
    }
  });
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
  draw_file(path, W, H, [&](cairo_t* cr) {
    for (int r = 0; r < ny; ++r) {
      for (int ci = 0; ci < nx; ++ci) {
        const double cx = left + ci * cell_w, cy = top + (ny - 1 - r) * cell_h;
        const double v = values[static_cast<std::size_t>(r)][static_cast<std::size_t>(ci)];
        if (!std::isfinite(v)) {  // no data: hatched
          cairo_save(cr);
          cairo_rectangle(cr, cx, cy, cell_w, cell_h);
          cairo_clip(cr);
          for (int d = -cell_h; d < cell_w; d += 8) line(cr, cx + d, cy + cell_h, cx + d + cell_h, cy, {200, 200, 200}, 1);
          cairo_restore(cr);
          continue;
        }
        const double u = (v - lo) / (hi - lo);
        rectangle(cr, cx, cy, cell_w, cell_h, viridis(u), 0);
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3g", v);
        text(cr, buf, cx + cell_w / 2.0 - text_width(cr, buf, kTick) / 2, cy + cell_h / 2.0 + 4, kTick,
             u > 0.6 ? kBlack : Color{255, 255, 255});
      }
    }
    for (int ci = 0; ci < nx; ++ci) {
      const std::string& t = x_ticks[static_cast<std::size_t>(ci)];
      text(cr, t, left + ci * cell_w + cell_w / 2.0 - text_width(cr, t, kTick) / 2, top + ny * cell_h + 18, kTick);
    }
    for (int r = 0; r < ny; ++r) {
      const std::string& t = y_ticks[static_cast<std::size_t>(r)];
      text(cr, t, left - 8 - text_width(cr, t, kTick), top + (ny - 1 - r) * cell_h + cell_h / 2.0 + 4, kTick);
    }
    text(cr, title, left, 28, kTitle, kBlack, true);
    text(cr, xlabel, left + nx * cell_w / 2.0 - text_width(cr, xlabel, kLabel) / 2, H - 16);
    vertical_text(cr, ylabel, 18, top + ny * cell_h / 2.0);
    // Colour bar: a vector gradient through the same viridis samples as the cells.
    const double bx = left + nx * cell_w + 30, bh = ny * cell_h;
    cairo_pattern_t* g = cairo_pattern_create_linear(0, top + bh, 0, top);
    for (std::size_t i = 0; i < kViridis.size(); ++i) {
      const Color& c = kViridis[i];
      cairo_pattern_add_color_stop_rgb(g, static_cast<double>(i) / (kViridis.size() - 1), c[0] / 255.0, c[1] / 255.0,
                                       c[2] / 255.0);
    }
    cairo_rectangle(cr, bx, top, 20, bh);
    cairo_set_source(cr, g);
    cairo_fill(cr);
    cairo_pattern_destroy(g);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", hi);
    text(cr, buf, bx + 26, top + 10, kTick);
    std::snprintf(buf, sizeof buf, "%.3g", lo);
    text(cr, buf, bx + 26, top + bh, kTick);
    vertical_text(cr, value_label, bx + 90, top + bh / 2);
  });
}

}  // namespace mrio::plot
