// Whole-body centre of mass for the gait.
#include "controllers/gait/body_mass.h"

#include <algorithm>
#include <string>

#include "sim/core/error.h"

namespace bunnysim {

BodyMassModel body_mass_from_model(const RobotModel& model, const LegGeometry& left,
                                   const LegGeometry& right) {
  // Mark the twelve leg links (the child links of the leg joints).
  std::vector<bool> in_leg(model.links().size(), false);
  for (const LegGeometry* leg : {&left, &right}) {
    for (const std::string& name : leg->joint_names) {
      const int j = model.find_joint(name);
      if (j < 0) {
        throw SimError("body mass: joint '" + name + "' not found in the model",
                       ErrorContext{model.source_path(), 0, 0, std::nullopt, "gait"});
      }
      in_leg[static_cast<std::size_t>(model.joints()[static_cast<std::size_t>(j)].child_link)] =
          true;
    }
  }
  // Sum the other links at the zero pose.
  const std::vector<Eigen::Isometry3d> X_BL = model.link_poses();
  BodyMassModel body;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    const Inertial& inertial = model.links()[i].inertial;
    body.total_mass_kg += inertial.mass_kg;
    if (in_leg[i]) continue;
    body.upper_mass_kg += inertial.mass_kg;
    moment += inertial.mass_kg * (X_BL[i] * inertial.p_LCm);
  }
  if (body.upper_mass_kg > 0.0) body.p_B_upper_com_m = moment / body.upper_mass_kg;
  return body;
}

Eigen::Vector3d centre_of_mass_B(const BodyMassModel& body, const LegGeometry& left,
                                 const LegAngles& q_left, const LegGeometry& right,
                                 const LegAngles& q_right) {
  Eigen::Vector3d moment = body.upper_mass_kg * body.p_B_upper_com_m;
  double mass = body.upper_mass_kg;
  for (int side = 0; side < 2; ++side) {
    const LegGeometry& leg = side == 0 ? left : right;
    const auto X_BL = leg_link_poses(leg, side == 0 ? q_left : q_right);
    for (std::size_t j = 0; j < X_BL.size(); ++j) {
      moment += leg.link_mass[j].mass_kg * (X_BL[j] * leg.link_mass[j].p_LCm_m);
      mass += leg.link_mass[j].mass_kg;
    }
  }
  return mass > 0.0 ? Eigen::Vector3d(moment / mass) : Eigen::Vector3d::Zero();
}

}  // namespace bunnysim
