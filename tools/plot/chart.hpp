#pragma once
/// Small charts for milli-rio's figures, as PNG, SVG or PDF (by the file name's extension; cairo stays in
/// chart.cpp): x-y charts with axes, "nice" ticks, labels and a legend (lines, markers, segments, each legend
/// entry drawn as its series is), stacked panels, and heatmaps with a colour bar.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mrio::plot {

/// RGB colour.
using Color = std::array<std::uint8_t, 3>;
/// A qualitative palette (tab10-like) for series k.
Color palette(std::size_t k);
constexpr Color kBlack{0, 0, 0}, kGray{170, 170, 170}, kRed{214, 39, 40}, kBlue{31, 119, 180};

enum class Marker { kNone, kDot, kCross, kCircle };

struct Series {
  std::string label;  ///< empty: not in the legend
  std::vector<double> x, y;
  Color color = kBlack;
  bool line = true;  ///< connect the points
  int line_width = 2;
  Marker marker = Marker::kNone;
  std::vector<double> marker_size;  ///< per point radius [px]; empty: marker_radius for all
  double marker_radius = 3.0;
};

/// One segment (e.g. an association match), drawn over the series.
struct Segment {
  double x0, y0, x1, y1;
  Color color = kGray;
  int width = 1;
};

class Chart {
 public:
  Chart(std::string title, std::string xlabel, std::string ylabel);
  Chart& add(Series s);
  Chart& add(Segment s);
  /// Same scale on both axes (top views).
  Chart& equal_aspect(bool on = true);
  /// Fixed axis ranges (default: the data's, padded).
  Chart& x_range(double lo, double hi);
  Chart& y_range(double lo, double hi);
  /// A note under the title.
  Chart& subtitle(std::string text);

  /// Writes the chart, w x h pixels (PNG) or points (SVG, PDF), in the format of the path's extension.
  /// Throws Error if nothing was added, the extension is none of those, or the file cannot be written.
  void save(const std::string& path, int w = 900, int h = 650) const;

  struct Impl;  // drawing helpers, in chart.cpp

 private:
  friend void save_stacked(const std::vector<const Chart*>&, const std::string&, int, int);
  std::string title_, xlabel_, ylabel_, subtitle_;
  std::vector<Series> series_;
  std::vector<Segment> segments_;
  bool equal_ = false;
  bool fixed_x_ = false, fixed_y_ = false;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
};

/// Charts one above the other in one figure (w wide, h_each per chart), format by extension.
void save_stacked(const std::vector<const Chart*>& charts, const std::string& path, int w = 900, int h_each = 380);

/// A heatmap: values[row][col] (NaN: no data, drawn hatched), rows along y from bottom to top, each cell
/// labelled with its value; a colour bar names the metric. Throws Error on a shape mismatch.
void save_heatmap(const std::string& path, const std::string& title, const std::string& xlabel,
                  const std::vector<std::string>& x_ticks, const std::string& ylabel,
                  const std::vector<std::string>& y_ticks, const std::vector<std::vector<double>>& values,
                  const std::string& value_label);

/// The files a figure is written as: base + ".png" (raster), ".svg" and ".pdf" (vector, for papers).
std::vector<std::string> figure_paths(const std::string& base);

/// "Nice" tick positions covering [lo, hi] (1, 2, 5 x 10^k steps), about n of them.
std::vector<double> nice_ticks(double lo, double hi, int n = 6);

}  // namespace mrio::plot
