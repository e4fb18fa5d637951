// ZMP preview control: the cart-table output equation, rest, anticipation and tracking of a ZMP
// step and of a walking-like ZMP pattern (Kajita et al., ICRA 2003, Fig. 6–7), bad parameters.
#include "controllers/gait/zmp_preview.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/core/error.h"

namespace bunnysim {
namespace {

// Runs the controller over a reference (held at its last value past the end); returns the ZMP
// and CoM position of each sample.
struct Trace {
  std::vector<double> zmp;
  std::vector<double> com;
};
Trace simulate(const ZmpPreviewController& ctl, const std::vector<double>& ref, int samples) {
  const auto n = static_cast<std::size_t>(ctl.config().preview_samples);
  std::vector<double> window(n + 1);
  ZmpPreviewController::AxisState s = ctl.rest_state(ref.front());
  Trace run;
  for (int k = 0; k < samples; ++k) {
    for (std::size_t j = 0; j <= n; ++j) {
      window[j] = ref[std::min(ref.size() - 1, static_cast<std::size_t>(k) + j)];
    }
    run.zmp.push_back(ctl.zmp(s));
    run.com.push_back(s.c_m);
    ctl.step(&s, window.data());
  }
  return run;
}

TEST(ZmpPreview, OutputIsTheCartTableZmp) {
  // Cart-table model (Kajita 2003, eq. 2): p = x − (z_c / g)·ẍ.
  ZmpPreviewConfig config;
  config.com_height_m = 0.28;
  const ZmpPreviewController ctl(config);
  ZmpPreviewController::AxisState s;
  s.c_m = 0.1;
  s.cdd_mps2 = 2.0;
  EXPECT_NEAR(ctl.zmp(s), 0.1 - 0.28 / 9.81 * 2.0, 1e-15);
  EXPECT_GT(ctl.gain_integral(), 0.0);
  EXPECT_EQ(ctl.gain_preview().size(), 160u);
  // The preview gains fade: the far future matters little (Kajita 2003, Fig. 5).
  EXPECT_LT(std::abs(ctl.gain_preview().back()), 1e-3 * std::abs(ctl.gain_preview().front()));
}

TEST(ZmpPreview, RestStateStaysAtRest) {
  const ZmpPreviewController ctl(ZmpPreviewConfig{});
  const Trace run = simulate(ctl, std::vector<double>(10, 0.037), 1000);
  for (double c : run.com)
    EXPECT_NEAR(c, 0.037, 1e-12);
}

TEST(ZmpPreview, StepIsAnticipatedAndTracked) {
  const ZmpPreviewController ctl(ZmpPreviewConfig{});
  std::vector<double> ref(300, 0.0);
  ref.resize(1000, 0.05);  // a 5 cm ZMP step at sample 300 (t = 3 s)
  const Trace run = simulate(ctl, ref, 1000);
  // The CoM moves before the step (the preview), the ZMP first the other way (non-minimum phase).
  EXPECT_GT(run.com[290], 0.005);
  EXPECT_LT(*std::min_element(run.zmp.begin(), run.zmp.begin() + 300), -0.001);
  // One second after the step the ZMP and the CoM are on the new reference.
  EXPECT_NEAR(run.zmp[400], 0.05, 1e-3);
  EXPECT_NEAR(run.com[999], 0.05, 1e-5);
}

TEST(ZmpPreview, TracksAWalkingZmpPattern) {
  // Alternating ±4 cm ZMP every 0.5 s with 0.1 s linear transfers (a lateral walking pattern).
  const ZmpPreviewController ctl(ZmpPreviewConfig{});
  std::vector<double> ref(100, 0.0);
  double from = 0.0;
  for (int step = 0; step < 12; ++step) {
    const double to = (step % 2 == 0) ? 0.04 : -0.04;
    for (int k = 0; k < 50; ++k)
      ref.push_back(k < 10 ? from + (to - from) * k / 10.0 : to);
    from = to;
  }
  for (int k = 0; k < 10; ++k)
    ref.push_back(from * (1.0 - k / 10.0));
  ref.resize(ref.size() + 300, 0.0);
  const Trace run = simulate(ctl, ref, static_cast<int>(ref.size()));
  double max_err = 0.0;
  double max_com = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    max_err = std::max(max_err, std::abs(run.zmp[k] - ref[k]));
    max_com = std::max(max_com, std::abs(run.com[k]));
  }
  EXPECT_LT(max_err, 0.01);
  // The CoM sways less than the ZMP (it stays between the feet).
  EXPECT_LT(max_com, 0.04);
  EXPECT_GT(max_com, 0.01);
}

TEST(ZmpPreview, BadParametersThrow) {
  ZmpPreviewConfig c;
  c.com_height_m = 0.0;
  EXPECT_THROW(ZmpPreviewController{c}, SimError);
  c = ZmpPreviewConfig{};
  c.preview_samples = 0;
  EXPECT_THROW(ZmpPreviewController{c}, SimError);
  c = ZmpPreviewConfig{};
  c.r_input = -1.0;
  EXPECT_THROW(ZmpPreviewController{c}, SimError);
}

}  // namespace
}  // namespace bunnysim
