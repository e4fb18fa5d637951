#include "sim/scene/divergence_hint.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace bunnysim {
namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;
// How far from its default a value must be to be named: far enough that a user's deliberate
// tuning (a stiffer PD, a 1.5 ms step) is not blamed, near enough to catch what was measured to
// diverge (docs/physics.md, "Divergence").
constexpr double kSuspectFactor = 10.0;

std::string number(double value) {
  std::ostringstream out;
  out.precision(4);
  out << value;
  return out.str();
}

}  // namespace

std::string divergence_hint(const Scene& scene) {
  const PhysicsConfig physics;  // the defaults
  const PdConfig pd;
  std::vector<std::string> causes;

  const double g = scene.physics.gravity_m_s2.norm();
  if (g > 2.0 * kStandardGravity_m_s2) {
    causes.push_back("physics.gravity_m_s2 is " + number(g / kStandardGravity_m_s2) +
                     "x standard gravity (" + number(g) + " m/s²)");
  }
  if (scene.physics.step > physics.step) {
    causes.push_back("physics.step_ms is " + number(seconds_from_ticks(scene.physics.step) * 1e3) +
                     " (the default, 1, is the longest the servo-laden links were measured stable "
                     "at)");
  }
  if (scene.physics.solver == PhysicsConfig::Solver::kQuickStep &&
      scene.physics.exact_above_rad_s == 0.0) {
    causes.push_back(
        "physics.exact_above_rad_s is 0, so quick-step never hands a fall to the exact solver");
  }
  if (scene.physics.erp > 0.8) {
    causes.push_back("physics.erp is " + number(scene.physics.erp) + " (default " +
                     number(physics.erp) + ")");
  }
  if (scene.robot.actuation == RobotConfig::Actuation::kPd ||
      scene.robot.actuation == RobotConfig::Actuation::kServos) {
    // The PD stand-in also drives joints that have no servo model.
    if (scene.robot.pd.kp_Nm_per_rad > kSuspectFactor * pd.kp_Nm_per_rad) {
      causes.push_back("robot.pd.kp_Nm_per_rad is " + number(scene.robot.pd.kp_Nm_per_rad) + " (" +
                       number(scene.robot.pd.kp_Nm_per_rad / pd.kp_Nm_per_rad) + "x the default " +
                       number(pd.kp_Nm_per_rad) + ")");
    }
    if (scene.robot.pd.kd_Nm_s_per_rad > kSuspectFactor * pd.kd_Nm_s_per_rad) {
      causes.push_back("robot.pd.kd_Nm_s_per_rad is " + number(scene.robot.pd.kd_Nm_s_per_rad) +
                       " (" + number(scene.robot.pd.kd_Nm_s_per_rad / pd.kd_Nm_s_per_rad) +
                       "x the default " + number(pd.kd_Nm_s_per_rad) + ")");
    }
  }
  for (const ObjectConfig& object : scene.objects) {
    if (object.kind == ObjectConfig::Kind::kBall && object.mass_kg < 0.01) {
      causes.push_back("world.objects." + object.name + ".mass_kg is " + number(object.mass_kg) +
                       " kg (a light body against heavy ones stiffens the contact)");
    }
  }

  std::string hint;
  if (causes.empty()) {
    hint =
        "likely cause: no scene value stands out; try --set physics.solver=exact or --set "
        "physics.step_ms=0.5";
  } else {
    hint = "likely cause: ";
    for (std::size_t i = 0; i < causes.size(); ++i)
      hint += (i > 0 ? "; " : "") + causes[i];
    hint += "; change it";
  }
  return hint + " (docs/physics.md, \"Divergence\")";
}

}  // namespace bunnysim
