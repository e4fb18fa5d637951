// A line plot as a PNG (OpenCV drawing): time on x, one or more series on y, axes with ticks,
// a legend. For the run folder's diagnostic plots (docs/outputs.md); written atomically through
// the run folder.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "sim/record/run_folder.h"

namespace bunnysim {

struct PlotSeries {
  std::string name;
  std::vector<double> values;  ///< one per time sample
  std::array<int, 3> bgr = {40, 40, 200};
};

/// Draws `series` against `t_s` (seconds) and writes `file_name` (PNG) into `folder`.
/// Throws SimError when a series' length differs from t_s's or the file cannot be written.
void write_line_plot(RunFolder& folder, const std::string& file_name, const std::string& title,
                     const std::string& y_label, std::span<const double> t_s,
                     const std::vector<PlotSeries>& series);

/// The PNG bytes of the same plot (for tests).
std::vector<unsigned char> line_plot_png(const std::string& title, const std::string& y_label,
                                         std::span<const double> t_s,
                                         const std::vector<PlotSeries>& series);

}  // namespace bunnysim
