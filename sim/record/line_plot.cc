#include "sim/record/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/core/error.h"

namespace bunnysim {

namespace {

constexpr int kWidth = 900;
constexpr int kHeight = 420;
constexpr int kLeft = 70, kRight = 20, kTop = 40, kBottom = 50;

std::string label(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

}  // namespace

std::vector<unsigned char> line_plot_png(const std::string& title, const std::string& y_label,
                                         std::span<const double> t_s,
                                         const std::vector<PlotSeries>& series) {
  for (const PlotSeries& s : series) {
    if (s.values.size() != t_s.size()) {
      throw SimError("plot '" + title + "': series '" + s.name + "' has " +
                     std::to_string(s.values.size()) + " values for " + std::to_string(t_s.size()) +
                     " times");
    }
  }
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  double t0 = t_s.empty() ? 0.0 : t_s.front();
  double t1 = t_s.empty() ? 1.0 : t_s.back();
  if (t1 <= t0) t1 = t0 + 1.0;
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (const PlotSeries& s : series) {
    for (const double v : s.values) {
      if (!std::isfinite(v)) continue;
      lo = any ? std::min(lo, v) : v;
      hi = any ? std::max(hi, v) : v;
      any = true;
    }
  }
  if (!any || hi - lo < 1e-9) {
    lo -= 1.0;
    hi += 1.0;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const int w = kWidth - kLeft - kRight, h = kHeight - kTop - kBottom;
  const auto px = [&](double t) {
    return kLeft + static_cast<int>(std::lround((t - t0) / (t1 - t0) * w));
  };
  const auto py = [&](double v) {
    return kTop + static_cast<int>(std::lround((hi - v) / (hi - lo) * h));
  };
  const cv::Scalar grey(200, 200, 200), black(0, 0, 0);
  for (int k = 0; k <= 5; ++k) {
    const double t = t0 + (t1 - t0) * k / 5.0;
    const double v = lo + (hi - lo) * k / 5.0;
    cv::line(img, {px(t), kTop}, {px(t), kTop + h}, grey, 1);
    cv::line(img, {kLeft, py(v)}, {kLeft + w, py(v)}, grey, 1);
    cv::putText(img, label(t), {px(t) - 12, kTop + h + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black,
                1, cv::LINE_AA);
    cv::putText(img, label(v), {5, py(v) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, {kLeft, kTop}, {kLeft + w, kTop + h}, black, 1);
  cv::putText(img, title, {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img, "time (s)", {kLeft + w / 2 - 30, kHeight - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              black, 1, cv::LINE_AA);
  cv::putText(img, y_label, {kLeft + 5, kTop + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
              cv::LINE_AA);
  int legend_y = kTop + 15;
  for (const PlotSeries& s : series) {
    const cv::Scalar colour(s.bgr[0], s.bgr[1], s.bgr[2]);
    std::vector<cv::Point> line;
    line.reserve(s.values.size());
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      if (std::isfinite(s.values[i])) line.emplace_back(px(t_s[i]), py(s.values[i]));
    }
    if (line.size() > 1) cv::polylines(img, line, false, colour, 1, cv::LINE_AA);
    cv::line(img, {kLeft + w - 200, legend_y - 4}, {kLeft + w - 170, legend_y - 4}, colour, 2);
    cv::putText(img, s.name, {kLeft + w - 165, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
    legend_y += 18;
  }
  std::vector<unsigned char> png;
  cv::imencode(".png", img, png);
  return png;
}

void write_line_plot(RunFolder& folder, const std::string& file_name, const std::string& title,
                     const std::string& y_label, std::span<const double> t_s,
                     const std::vector<PlotSeries>& series) {
  const std::vector<unsigned char> png = line_plot_png(title, y_label, t_s, series);
  folder.write_text(file_name,
                    std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace bunnysim
