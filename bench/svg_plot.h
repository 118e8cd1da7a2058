// A small SVG line-plot writer for the benchmark figures: axes with ticks and
// labels, a legend, several series, optional log y. No dependencies, so the
// figures can be regenerated anywhere the benchmark builds.
#pragma once

#include <string>
#include <vector>

namespace gapless::svg {

struct Series {
  std::string name;
  std::vector<double> x, y;  // NaN or (log y) non-positive y breaks the line
  std::string color;         // CSS colour; empty: taken from the palette
  bool dashed = false;
  bool markers = true;       // a small circle at every point
};

struct Plot {
  std::string title, x_label, y_label;
  bool log_y = false;
  double width = 720, height = 440;  // px
  std::vector<Series> series;
  std::vector<double> x_marks;  // broken vertical reference lines
  std::string note;             // small text under the x label (e.g. subsampling)
};

// The whole SVG document.
std::string render(const Plot& plot);

// Writes render(plot) to `path`; false when the file cannot be written.
bool write(const Plot& plot, const std::string& path);

}  // namespace gapless::svg
