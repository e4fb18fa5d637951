// The walking pattern generator on the Bunny model (models/bunny.urdf): ZMP inside the support
// polygon, commanded speeds in the footstep plan, continuity of the joint angles, joint limits
// and reach over the command envelope, feet never crossing, start and stop, determinism, no
// allocation per step, the balance hook and the arm swing.
#include "controllers/gait/walk_pattern.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <ostream>
#include <string>
#include <vector>

#include "sim/core/error.h"
#include "sim/model/robot_model.h"

// Counts operator new calls, for the allocation-free test.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop

namespace bunnysim {
namespace {

// AX-12+ no-load speed, 59 rpm = 6.18 rad/s (AX-12+ e-manual; docs/model.md joint velocity).
constexpr double kAx12SpeedRadps = 59.0 * 2.0 * 3.14159265358979323846 / 60.0;

const WalkModel& bunny() {
  static const WalkModel kModel = walk_model_from_model(
      RobotModel::load(std::string(BUNNYSIM_SOURCE_DIR) + "/models/bunny.urdf"));
  return kModel;
}

WalkParams bunny_params() {
  return WalkParams{};
}

using Polygon = std::vector<Eigen::Vector2d>;

// Corners of a sole rectangle on the ground, counter-clockwise.
Polygon footprint(const LegGeometry& leg, const Pose2& foot) {
  const double hx = 0.5 * leg.foot_size_m.x();
  const double hy = 0.5 * leg.foot_size_m.y();
  const Eigen::Vector2d c = leg.foot_centre_S_m;
  Polygon p;
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(hx, -hy), Eigen::Vector2d(hx, hy),
                                   Eigen::Vector2d(-hx, hy), Eigen::Vector2d(-hx, -hy)}) {
    p.push_back(transform_point(foot, c + d));
  }
  return p;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull, counter-clockwise (Andrew's monotone chain).
Polygon convex_hull(Polygon pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  Polygon hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0)
      --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0)
      --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

// Signed distance of p to the boundary of a counter-clockwise convex polygon, > 0 inside.
double inside_margin(const Polygon& poly, const Eigen::Vector2d& p) {
  double m = 1e9;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    m = std::min(m, e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x()));
  }
  return m;
}

double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// Clearance between two convex polygons; negative when they overlap (separating axis test).
double clearance(const Polygon& a, const Polygon& b) {
  for (const Polygon* poly : {&a, &b}) {
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % poly->size()] - (*poly)[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
      for (const auto& p : a)
        amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b)
        bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      if (amax < bmin || bmax < amin) {
        double d = 1e9;
        for (std::size_t j = 0; j < a.size(); ++j) {
          for (std::size_t k = 0; k < b.size(); ++k) {
            d = std::min(d, point_segment(a[j], b[k], b[(k + 1) % b.size()]));
            d = std::min(d, point_segment(b[k], a[j], a[(j + 1) % a.size()]));
          }
        }
        return d;
      }
    }
  }
  return -1.0;
}

// What a run measured.
struct Stats {
  double min_zmp_margin_m = 1e9;    // ZMP of the LIPM to the support polygon's edge
  double min_ref_margin_m = 1e9;    // ZMP reference to the edge
  double max_joint_step_rad = 0.0;  // largest change of any of the 14 angles in one cycle
  double min_feet_clearance_m = 1e9;
  double max_com_placement_m = 0.0;  // whole-body CoM of the pose vs the planned CoM
  double max_lift_m = 0.0;
  bool all_reachable = true;
  bool all_within_limits = true;
  std::vector<PlannedStep> landed;  // each step as it became current
  std::vector<WalkOutput> outputs;
};

Stats run(WalkPatternGenerator& gen, int cycles,
          const std::function<WalkCommand(std::int64_t)>& command) {
  Stats st;
  std::array<double, 14> prev = gen.output().joint_angles();
  std::int64_t step_index = gen.output().step_index;
  for (int k = 0; k < cycles; ++k) {
    gen.set_command(command(gen.output().cycle));
    const WalkOutput& o = gen.step();
    st.outputs.push_back(o);
    if (o.step_index != step_index) {
      st.landed.push_back(gen.plan()[0]);
      step_index = o.step_index;
    }
    // Support polygon: the stance foot in single support, both feet's hull in double support.
    const Polygon left = footprint(bunny().left, o.left_foot);
    const Polygon right = footprint(bunny().right, o.right_foot);
    Polygon support;
    if (o.phase == SupportPhase::kLeft) {
      support = left;
    } else if (o.phase == SupportPhase::kRight) {
      support = right;
    } else {
      Polygon all = left;
      all.insert(all.end(), right.begin(), right.end());
      support = convex_hull(all);
    }
    st.min_zmp_margin_m = std::min(st.min_zmp_margin_m, inside_margin(support, o.p_WZmp_m));
    st.min_ref_margin_m = std::min(st.min_ref_margin_m, inside_margin(support, o.p_WZmpRef_m));
    st.min_feet_clearance_m = std::min(st.min_feet_clearance_m, clearance(left, right));
    st.max_com_placement_m =
        std::max(st.max_com_placement_m, (o.p_WComBody_m.head<2>() - o.p_WCom_m.head<2>()).norm());
    st.max_lift_m = std::max({st.max_lift_m, o.X_WSl.translation().z(), o.X_WSr.translation().z()});
    st.all_reachable = st.all_reachable && o.reachable;
    st.all_within_limits = st.all_within_limits && o.within_limits;
    const std::array<double, 14> q = o.joint_angles();
    for (std::size_t j = 0; j < q.size(); ++j) {
      st.max_joint_step_rad = std::max(st.max_joint_step_rad, std::abs(q[j] - prev[j]));
    }
    prev = q;
  }
  return st;
}

WalkCommand walk(double vx, double vy, double wz) {
  return WalkCommand{vx, vy, wz, true};
}

// Mean velocity of the footstep plan in steady state, in the body frame: the motion of the body
// centre frame the footholds are placed from, step by step in its own frame, averaged over `n`
// steps (an even number: sideways and turning, the leading and following steps differ).
struct PlanSpeed {
  double vx_mps, vy_mps, wz_radps;
};
PlanSpeed plan_speed(const std::vector<PlannedStep>& steps, std::size_t first, std::size_t n,
                     double step_period_s) {
  PlanSpeed v{0.0, 0.0, 0.0};
  for (std::size_t i = first; i < first + n; ++i) {
    const Pose2& a = steps.at(i).centre;
    const Pose2& b = steps.at(i + 1).centre;
    const double c = std::cos(a.yaw_rad);
    const double s = std::sin(a.yaw_rad);
    const double dx = b.x_m - a.x_m;
    const double dy = b.y_m - a.y_m;
    v.vx_mps += (c * dx + s * dy) / (static_cast<double>(n) * step_period_s);
    v.vy_mps += (-s * dx + c * dy) / (static_cast<double>(n) * step_period_s);
    v.wz_radps += (b.yaw_rad - a.yaw_rad) / (static_cast<double>(n) * step_period_s);
  }
  return v;
}

TEST(WalkParams, DefaultCentreOfMassIsTheUrdfs) {
  // The defaults' p_TCom_m is the URDF's whole-body CoM at the walking stance.
  const WalkParams from_model = walk_params_from_model(bunny());
  const WalkParams defaults;
  EXPECT_LT((from_model.p_TCom_m - defaults.p_TCom_m).norm(), 0.0005)
      << from_model.p_TCom_m.transpose();
  // LIPM height: the CoM is about 0.28 m above the soles when crouched (0.3025 m at the zero
  // pose, docs/model.md); the brief's guess was 0.20–0.25 m.
  const WalkPatternGenerator gen(bunny(), defaults);
  EXPECT_NEAR(gen.com_height_m(), 0.28, 0.01);
  EXPECT_NEAR(defaults.foot_separation_m, 2.0 * bunny().left.p_BY_m.y(), 1e-12);
  std::printf("CoM at the walking stance: (%.1f, %.1f, %.1f) mm in T, LIPM height %.1f mm\n",
              1e3 * from_model.p_TCom_m.x(), 1e3 * from_model.p_TCom_m.y(),
              1e3 * from_model.p_TCom_m.z(), 1e3 * gen.com_height_m());
}

TEST(WalkParams, BadValuesThrowNamingThem) {
  auto expect_bad = [](const std::function<void(WalkParams&)>& change, const std::string& needle) {
    WalkParams p;
    change(p);
    try {
      WalkPatternGenerator gen(bunny(), p);
      ADD_FAILURE() << needle << ": no error";
    } catch (const SimError& e) {
      EXPECT_NE(e.message().find(needle), std::string::npos) << e.message();
      EXPECT_EQ(e.context().component, "gait");
    }
  };
  expect_bad([](WalkParams& p) { p.step_period_s = 0.01; }, "step_period_s");
  expect_bad([](WalkParams& p) { p.double_support_ratio = 0.0; }, "double_support_ratio");
  expect_bad([](WalkParams& p) { p.torso_height_m = -1.0; }, "torso_height_m");
  expect_bad([](WalkParams& p) { p.foot_lift_m = std::nan(""); }, "foot_lift_m");
  expect_bad([](WalkParams& p) { p.vx_min_mps = 0.1; }, "velocity limits");
}

TEST(WalkPattern, StandsStillWithTheWeightBetweenTheFeet) {
  WalkPatternGenerator gen(bunny(), bunny_params(), Pose2{0.3, -0.2, 0.5});
  const WalkOutput first = gen.output();
  const Stats st = run(gen, 200, [](std::int64_t) { return WalkCommand{}; });
  const WalkOutput& o = gen.output();
  EXPECT_FALSE(o.walking);
  EXPECT_EQ(o.phase, SupportPhase::kDouble);
  EXPECT_EQ(st.max_joint_step_rad, 0.0);
  EXPECT_EQ(o.joint_angles(), first.joint_angles());
  EXPECT_TRUE(o.reachable && o.within_limits);
  // The CoM over the middle of the foot centres, the feet at ±separation/2 about the start point.
  const Eigen::Vector2d mid = 0.5 * (gen.foot_centre_W(o.left_foot, Side::kLeft) +
                                     gen.foot_centre_W(o.right_foot, Side::kRight));
  EXPECT_LT((o.p_WCom_m.head<2>() - mid).norm(), 1e-12);
  EXPECT_LT((o.p_WComBody_m.head<2>() - mid).norm(), 2e-4);
  EXPECT_NEAR(std::hypot(o.left_foot.x_m - o.right_foot.x_m, o.left_foot.y_m - o.right_foot.y_m),
              0.066, 1e-12);
  // Left and right legs mirror each other (shared axes: roll and yaw change sign).
  EXPECT_NEAR(o.left_q_rad[kHipRoll], -o.right_q_rad[kHipRoll], 1e-3);
  EXPECT_NEAR(o.left_q_rad[kKnee], o.right_q_rad[kKnee], 1e-3);
  EXPECT_GT(o.left_q_rad[kKnee], 0.5);
  std::printf("stance: hip pitch %.3f, knee %.3f, ankle pitch %.3f rad\n", o.left_q_rad[kHipPitch],
              o.left_q_rad[kKnee], o.left_q_rad[kAnklePitch]);
}

// One scenario of the brief: walking with a fixed command from standing, then stopping.
struct Scenario {
  const char* name;
  double vx, vy, wz;
};

// Printed by name in test listings (the default prints the bytes, a pointer among them).
void PrintTo(const Scenario& s, std::ostream* os) {
  *os << s.name;
}

class WalkScenario : public ::testing::TestWithParam<Scenario> {};

TEST_P(WalkScenario, ZmpStaysInsideTheSupportAndThePlanKeepsTheSpeed) {
  const Scenario sc = GetParam();
  WalkPatternGenerator gen(bunny(), bunny_params());
  const int walk_cycles = 1200;  // 12 s
  Stats st = run(gen, walk_cycles + 400, [&](std::int64_t c) {
    return c < walk_cycles ? walk(sc.vx, sc.vy, sc.wz) : WalkCommand{};
  });
  // Steady state: from step 6 (3.6 s, the command filter long settled) over 10 steps (5 s).
  const double T = gen.step_cycles() * gen.params().control_period_s;
  const PlanSpeed v = plan_speed(st.landed, 6, 10, T);
  std::printf(
      "%-10s plan speed (%.4f, %.4f, %.4f) for (%.3f, %.3f, %.3f); ZMP margin %.1f mm "
      "(reference %.1f); feet clearance %.1f mm; max joint step %.4f rad; CoM placement "
      "%.2f mm\n",
      sc.name, v.vx_mps, v.vy_mps, v.wz_radps, sc.vx, sc.vy, sc.wz, 1e3 * st.min_zmp_margin_m,
      1e3 * st.min_ref_margin_m, 1e3 * st.min_feet_clearance_m, st.max_joint_step_rad,
      1e3 * st.max_com_placement_m);
  // Speeds within 3 % of the command (plus 1 mm/s, 0.005 rad/s for the zero components).
  EXPECT_NEAR(v.vx_mps, sc.vx, 0.03 * std::abs(sc.vx) + 0.001);
  EXPECT_NEAR(v.vy_mps, sc.vy, 0.03 * std::abs(sc.vy) + 0.001);
  EXPECT_NEAR(v.wz_radps, sc.wz, 0.03 * std::abs(sc.wz) + 0.005);
  // Independently of the centre frames: the centre of mass moves at the command (straight walks,
  // in W) and the torso heading (between the feet) turns at it, over the same 5 s.
  const auto& a = st.outputs[static_cast<std::size_t>(st.landed[6].start_cycle - 1)];
  const auto& b = st.outputs[static_cast<std::size_t>(st.landed[16].start_cycle - 1)];
  if (sc.wz == 0.0) {
    EXPECT_NEAR((b.p_WCom_m.x() - a.p_WCom_m.x()) / (10 * T), sc.vx,
                0.03 * std::abs(sc.vx) + 0.001);
    EXPECT_NEAR((b.p_WCom_m.y() - a.p_WCom_m.y()) / (10 * T), sc.vy,
                0.03 * std::abs(sc.vy) + 0.001);
  }
  const double yaw_a = rpy_from_rotation(a.X_WT.linear()).z();
  const double yaw_b = rpy_from_rotation(b.X_WT.linear()).z();
  EXPECT_NEAR(std::remainder(yaw_b - yaw_a, 2.0 * 3.14159265358979323846) / (10 * T), sc.wz,
              0.03 * std::abs(sc.wz) + 0.005);
  // Every foothold is beside its centre frame: nominal separation, plus the turn spread for a
  // leading foot.
  for (std::size_t i = 1; i < st.landed.size(); ++i) {
    const PlannedStep& s = st.landed[i];
    if (s.kind != PlannedStep::Kind::kWalk || s.closing) continue;
    const Pose2 rel{std::cos(s.centre.yaw_rad) * (s.swing_target.x_m - s.centre.x_m) +
                        std::sin(s.centre.yaw_rad) * (s.swing_target.y_m - s.centre.y_m),
                    -std::sin(s.centre.yaw_rad) * (s.swing_target.x_m - s.centre.x_m) +
                        std::cos(s.centre.yaw_rad) * (s.swing_target.y_m - s.centre.y_m),
                    s.swing_target.yaw_rad - s.centre.yaw_rad};
    EXPECT_NEAR(rel.x_m, 0.0, 1e-12);
    EXPECT_NEAR(rel.yaw_rad, 0.0, 1e-12);
    EXPECT_GE(std::abs(rel.y_m), 0.5 * gen.params().foot_separation_m - 1e-12);
    EXPECT_LE(std::abs(rel.y_m),
              0.5 * gen.params().foot_separation_m +
                  gen.params().turn_spread_m_per_rad * 2.0 * std::abs(sc.wz) * T + 1e-12);
  }
  // ZMP inside the support polygon with a 10 mm margin (the sole is 61 mm wide), start and stop
  // included; the feet never touch (5 mm clearance between the sole rectangles).
  EXPECT_GT(st.min_zmp_margin_m, 0.010);
  EXPECT_GT(st.min_feet_clearance_m, 0.005);
  EXPECT_TRUE(st.all_reachable);
  EXPECT_TRUE(st.all_within_limits);
  EXPECT_LT(st.max_joint_step_rad, kAx12SpeedRadps * gen.params().control_period_s);
  EXPECT_LT(st.max_com_placement_m, 0.001);
  EXPECT_NEAR(st.max_lift_m, gen.params().foot_lift_m, 1e-4);
  // Stopped at the end: standing, feet side by side, the weight back in the middle.
  const WalkOutput& o = gen.output();
  EXPECT_FALSE(o.walking);
  EXPECT_NEAR(o.left_foot.yaw_rad, o.right_foot.yaw_rad, 1e-12);
  EXPECT_NEAR(std::hypot(o.left_foot.x_m - o.right_foot.x_m, o.left_foot.y_m - o.right_foot.y_m),
              gen.params().foot_separation_m, 1e-9);
  EXPECT_LT((o.p_WZmp_m - o.p_WZmpRef_m).norm(), 0.001);
}

INSTANTIATE_TEST_SUITE_P(
    Brief, WalkScenario,
    ::testing::Values(Scenario{"forward", 0.1, 0.0, 0.0}, Scenario{"diagonal", 0.07, -0.03, 0.0},
                      Scenario{"backward", -0.1, 0.0, 0.0}, Scenario{"left", 0.0, 0.04, 0.0},
                      Scenario{"right", 0.0, -0.04, 0.0}, Scenario{"turn_left", 0.0, 0.0, 0.3},
                      Scenario{"turn_right", 0.0, 0.0, -0.3}, Scenario{"arc", 0.07, 0.0, 0.25},
                      Scenario{"in_place", 0.0, 0.0, 0.0}),
    [](const ::testing::TestParamInfo<Scenario>& param_info) {
      return std::string(param_info.param.name);
    });

TEST(WalkPattern, WholeCommandEnvelopeStaysReachableInsideLimitsAndFeetApart) {
  // Every corner, edge and face centre of the clamped command box, 6 s each from standing.
  const WalkParams p = bunny_params();
  double worst_margin = 1e9;
  double worst_clearance = 1e9;
  double worst_step = 0.0;
  for (double vx : {p.vx_min_mps, 0.0, p.vx_max_mps}) {
    for (double vy : {-p.vy_max_mps, 0.0, p.vy_max_mps}) {
      for (double wz : {-p.wz_max_radps, 0.0, p.wz_max_radps}) {
        WalkPatternGenerator gen(bunny(), p);
        const Stats st = run(gen, 600, [&](std::int64_t) { return walk(vx, vy, wz); });
        EXPECT_TRUE(st.all_reachable) << vx << " " << vy << " " << wz;
        EXPECT_TRUE(st.all_within_limits) << vx << " " << vy << " " << wz;
        EXPECT_GT(st.min_feet_clearance_m, 0.003) << vx << " " << vy << " " << wz;
        EXPECT_GT(st.min_zmp_margin_m, 0.005) << vx << " " << vy << " " << wz;
        EXPECT_LT(st.max_joint_step_rad, kAx12SpeedRadps * p.control_period_s)
            << vx << " " << vy << " " << wz;
        worst_margin = std::min(worst_margin, st.min_zmp_margin_m);
        worst_clearance = std::min(worst_clearance, st.min_feet_clearance_m);
        worst_step = std::max(worst_step, st.max_joint_step_rad);
      }
    }
  }
  std::printf(
      "envelope: worst ZMP margin %.1f mm, worst feet clearance %.1f mm, max joint step "
      "%.4f rad\n",
      1e3 * worst_margin, 1e3 * worst_clearance, worst_step);
}

TEST(WalkPattern, ChangingCommandsGiveContinuousJointAngles) {
  // Target jumps every 1.3 s through the envelope (the generator rate-limits them): joint angles
  // change by less than the AX-12+ can move in one 10 ms cycle, the CoM has no jump.
  const WalkCommand sequence[] = {walk(0.1, 0, 0),      walk(-0.1, 0.03, 0),   walk(0.15, 0, 0.4),
                                  walk(0, -0.05, -0.4), walk(0.05, 0.05, 0),   walk(0, 0, 0),
                                  WalkCommand{},        walk(0.12, -0.02, 0.2)};
  WalkPatternGenerator gen(bunny(), bunny_params());
  const Stats st = run(gen, 1300, [&](std::int64_t c) { return sequence[(c / 130) % 8]; });
  EXPECT_TRUE(st.all_reachable);
  EXPECT_TRUE(st.all_within_limits);
  EXPECT_GT(st.min_zmp_margin_m, 0.005);
  EXPECT_GT(st.min_feet_clearance_m, 0.003);
  EXPECT_LT(st.max_joint_step_rad, kAx12SpeedRadps * gen.params().control_period_s);
  // The CoM moves without jumps: each step is its mean velocity × dt (trapezoid rule; exact to
  // O(jerk·dt³)), and the velocity changes at most by the LIPM acceleration (g/z_c)(c − p) with
  // |c − p| under 7 cm, per cycle.
  const double dt = gen.params().control_period_s;
  double max_jump = 0.0;
  double max_dv = 0.0;
  for (std::size_t k = 1; k < st.outputs.size(); ++k) {
    const WalkOutput& o0 = st.outputs[k - 1];
    const WalkOutput& o1 = st.outputs[k];
    const Eigen::Vector2d dc = o1.p_WCom_m.head<2>() - o0.p_WCom_m.head<2>();
    max_jump = std::max(max_jump, (dc - 0.5 * dt * (o0.v_WCom_mps + o1.v_WCom_mps)).norm());
    max_dv = std::max(max_dv, (o1.v_WCom_mps - o0.v_WCom_mps).norm());
  }
  EXPECT_LT(max_jump, 1e-5);
  EXPECT_LT(max_dv, 9.81 / gen.com_height_m() * 0.07 * dt);
  std::printf("changing commands: max joint step %.4f rad (limit %.4f), ZMP margin %.1f mm\n",
              st.max_joint_step_rad, kAx12SpeedRadps * gen.params().control_period_s,
              1e3 * st.min_zmp_margin_m);
}

TEST(WalkPattern, CombinedCommandIsScaledIntoTheEllipsoid) {
  // Full speed on all three axes at once: each is scaled by 1/√3 (set_command).
  const WalkParams p = bunny_params();
  WalkPatternGenerator gen(bunny(), p);
  run(gen, 300, [&](std::int64_t) { return walk(1.0, 1.0, 1.0); });
  const WalkCommand& c = gen.output().command;
  EXPECT_NEAR(c.vx_mps, p.vx_max_mps / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c.vy_mps, p.vy_max_mps / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(c.wz_radps, p.wz_max_radps / std::sqrt(3.0), 1e-12);
  // Inside the ellipsoid nothing changes; the rate limit takes 0.1 / 0.3 s to get there.
  WalkPatternGenerator slow(bunny(), p);
  const Stats st = run(slow, 300, [&](std::int64_t) { return walk(0.05, -0.02, 0.1); });
  EXPECT_DOUBLE_EQ(slow.output().command.vx_mps, 0.05);
  EXPECT_DOUBLE_EQ(slow.output().command.vy_mps, -0.02);
  EXPECT_DOUBLE_EQ(slow.output().command.wz_radps, 0.1);
  EXPECT_NEAR(st.outputs[9].command.vx_mps, 10 * p.ax_max_mps2 * p.control_period_s, 1e-12);
}

TEST(WalkPattern, LeaningTorsoStillPlacesTheCentreOfMass) {
  WalkParams p = bunny_params();
  p.torso_pitch_rad = 0.1;
  WalkPatternGenerator gen(bunny(), p);
  const Stats st = run(gen, 600, [](std::int64_t) { return walk(0.08, 0.0, 0.0); });
  EXPECT_TRUE(st.all_reachable);
  EXPECT_TRUE(st.all_within_limits);
  EXPECT_LT(st.max_com_placement_m, 0.001);
  EXPECT_NEAR(rpy_from_rotation(gen.output().X_WT.linear()).y(), 0.1, 1e-12);
}

TEST(WalkPattern, SwingFootLiftsSmoothlyAndLandsFlat) {
  WalkPatternGenerator gen(bunny(), bunny_params());
  const Stats st = run(gen, 400, [](std::int64_t) { return walk(0.1, 0, 0); });
  // Lift: the apex is foot_lift_m in the middle of the single support; vertical speed at touch
  // down and lift off is zero (the profile 64 s³(1 − s)³ has zero slope at both ends).
  EXPECT_NEAR(st.max_lift_m, 0.025, 1e-4);
  double max_dz = 0.0;
  for (std::size_t k = 1; k < st.outputs.size(); ++k) {
    for (bool left : {true, false}) {
      const double z1 = (left ? st.outputs[k].X_WSl : st.outputs[k].X_WSr).translation().z();
      const double z0 =
          (left ? st.outputs[k - 1].X_WSl : st.outputs[k - 1].X_WSr).translation().z();
      if (z0 == 0.0 || z1 == 0.0) max_dz = std::max(max_dz, std::abs(z1 - z0));
    }
  }
  EXPECT_LT(max_dz, 0.0005);  // at most 0.5 mm in the first and last 10 ms of a swing
  // Soles stay level.
  for (const WalkOutput& o : st.outputs) {
    EXPECT_NEAR(o.X_WSl.linear()(2, 2), 1.0, 1e-12);
  }
}

TEST(WalkPattern, FirstStepSideFollowsTheCommand) {
  // Moving right, the right foot leads; moving left or straight, the left foot swings first.
  for (double vy : {-0.04, 0.0, 0.04}) {
    WalkPatternGenerator gen(bunny(), bunny_params());
    const Stats st = run(gen, 120, [&](std::int64_t) { return walk(0.0, vy, 0.0); });
    ASSERT_GE(st.landed.size(), 1u);
    EXPECT_EQ(st.landed[0].stance, vy < 0.0 ? Side::kLeft : Side::kRight) << vy;
  }
}

TEST(WalkPattern, StopsAndStartsAgain) {
  WalkPatternGenerator gen(bunny(), bunny_params());
  run(gen, 300, [](std::int64_t) { return walk(0.1, 0, 0); });
  EXPECT_TRUE(gen.output().walking);
  const Stats stop = run(gen, 300, [](std::int64_t) { return WalkCommand{}; });
  EXPECT_FALSE(gen.output().walking);
  EXPECT_GT(stop.min_zmp_margin_m, 0.01);
  const WalkOutput standing = gen.output();
  const Stats still = run(gen, 50, [](std::int64_t) { return WalkCommand{}; });
  EXPECT_LT(still.max_joint_step_rad, 1e-6);
  const Stats again = run(gen, 400, [](std::int64_t) { return walk(0.0, 0.0, 0.3); });
  EXPECT_TRUE(gen.output().walking);
  EXPECT_GT(again.min_zmp_margin_m, 0.01);
  EXPECT_GT(gen.output().left_foot.yaw_rad, standing.left_foot.yaw_rad + 0.3);
}

TEST(WalkPattern, IsDeterministic) {
  auto command = [](std::int64_t c) { return walk(0.1 * std::sin(0.01 * c), 0.02, 0.1); };
  WalkPatternGenerator a(bunny(), bunny_params());
  WalkPatternGenerator b(bunny(), bunny_params());
  const Stats sa = run(a, 700, command);
  const Stats sb = run(b, 700, command);
  for (std::size_t k = 0; k < sa.outputs.size(); ++k) {
    ASSERT_EQ(sa.outputs[k].joint_angles(), sb.outputs[k].joint_angles()) << k;
    ASSERT_EQ(sa.outputs[k].p_WCom_m, sb.outputs[k].p_WCom_m) << k;
  }
}

TEST(WalkPattern, StepDoesNotAllocate) {
  WalkPatternGenerator gen(bunny(), bunny_params());
  gen.set_command(walk(0.1, 0.02, 0.2));
  const long before = g_allocations.load();
  for (int k = 0; k < 1000; ++k) {
    if (k == 500) gen.set_command(WalkCommand{});
    gen.step();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter works: a vector allocates.
  std::vector<int> v(3);
  EXPECT_GT(g_allocations.load() - before, 0);
}

TEST(WalkPattern, BalanceFeedbackAddsGainTimesRateClamped) {
  WalkParams p = bunny_params();
  WalkPatternGenerator plain(bunny(), p);
  p.balance.hip_pitch_per_pitch_rate_s = 0.1;
  p.balance.ankle_pitch_per_pitch_rate_s = -0.2;
  p.balance.hip_roll_per_roll_rate_s = 0.05;
  p.balance.ankle_roll_per_roll_rate_s = 0.3;
  p.balance.max_offset_rad = 0.1;
  WalkPatternGenerator fed(bunny(), p);
  // Default gains: rates change nothing.
  plain.set_body_rates(1.0, 1.0);
  const WalkOutput a = plain.step();
  fed.set_body_rates(0.2, 0.3);
  const WalkOutput b = fed.step();
  WalkPatternGenerator ref(bunny(), bunny_params());
  const WalkOutput r = ref.step();
  EXPECT_EQ(a.joint_angles(), r.joint_angles());
  for (const auto& [q, q0] :
       {std::pair{b.left_q_rad, r.left_q_rad}, std::pair{b.right_q_rad, r.right_q_rad}}) {
    EXPECT_NEAR(q[kHipPitch] - q0[kHipPitch], 0.1 * 0.3, 1e-12);
    EXPECT_NEAR(q[kAnklePitch] - q0[kAnklePitch], -0.2 * 0.3, 1e-12);
    EXPECT_NEAR(q[kHipRoll] - q0[kHipRoll], 0.05 * 0.2, 1e-12);
    EXPECT_NEAR(q[kAnkleRoll] - q0[kAnkleRoll], 0.3 * 0.2, 1e-12);
    EXPECT_NEAR(q[kKnee] - q0[kKnee], 0.0, 1e-15);
  }
  // Clamped to ±max_offset_rad.
  fed.set_body_rates(10.0, 0.0);
  const WalkOutput c = fed.step();
  const WalkOutput r2 = ref.step();
  EXPECT_NEAR(c.left_q_rad[kAnkleRoll] - r2.left_q_rad[kAnkleRoll], 0.1, 1e-12);
}

TEST(WalkPattern, ArmsSwingAgainstTheLegs) {
  WalkPatternGenerator gen(bunny(), bunny_params());
  const Stats st = run(gen, 500, [](std::int64_t) { return walk(0.1, 0, 0); });
  int checked = 0;
  for (const WalkOutput& o : st.outputs) {
    const Eigen::Isometry3d X_TW = o.X_WT.inverse();
    const double dx = (X_TW * o.X_WSl).translation().x() - (X_TW * o.X_WSr).translation().x();
    if (std::abs(dx) < 0.02) continue;
    // Left foot ahead: left arm back (shoulder pitch > 0, docs/model.md), right arm forward.
    EXPECT_EQ(o.l_shoulder_pitch_rad > 0.0, dx > 0.0);
    EXPECT_NEAR(o.r_shoulder_pitch_rad, -o.l_shoulder_pitch_rad, 1e-15);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(WalkPattern, PlanCoversThePreviewAndFollowsTheCommand) {
  WalkPatternGenerator gen(bunny(), bunny_params());
  run(gen, 300, [](std::int64_t) { return walk(0.1, 0, 0); });
  const auto plan = gen.plan();
  ASSERT_GE(plan.size(), 4u);
  EXPECT_GE(plan.back().end_cycle, gen.output().cycle + gen.preview().config().preview_samples);
  for (std::size_t i = 1; i < plan.size(); ++i) {
    EXPECT_EQ(plan[i].start_cycle, plan[i - 1].end_cycle);
    EXPECT_NE(plan[i].stance, plan[i - 1].stance);  // feet alternate
    // Each future footstep 0.1 m/s × 0.5 s ahead of the previous one.
    const Pose2& prev_stance =
        plan[i - 1].stance == Side::kLeft ? plan[i - 1].left_start : plan[i - 1].right_start;
    const Pose2& stance = plan[i].stance == Side::kLeft ? plan[i].left_start : plan[i].right_start;
    EXPECT_NEAR(stance.x_m - prev_stance.x_m, 0.05, 1e-9);
  }
  EXPECT_EQ(gen.zmp_reference(gen.output().cycle), gen.output().p_WZmpRef_m);
}

}  // namespace
}  // namespace bunnysim
