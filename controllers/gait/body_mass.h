// Whole-body centre of mass of the Bunny for the walking gait: the two legs from their joint
// angles (leg_link_poses) and everything else (torso, arms, head, eyes, ears) as one lump fixed in
// the torso at the zero pose of its joints. The arm swing of the gait (a few degrees of shoulder
// pitch) is not included: it moves the centre of mass by well under a millimetre.
#pragma once

#include <Eigen/Geometry>

#include "controllers/gait/leg_kinematics.h"
#include "sim/model/robot_model.h"

namespace bunnysim {

/// Mass distribution of the robot as the gait sees it.
struct BodyMassModel {
  double total_mass_kg = 0.0;
  /// Every link that is not one of the twelve leg links, at the zero pose of its joints.
  double upper_mass_kg = 0.0;
  Eigen::Vector3d p_B_upper_com_m = Eigen::Vector3d::Zero();  ///< its centre of mass in B
};

/// The lump of the non-leg links from a loaded model (links() masses, link_poses() at zero).
/// `left` and `right` name the leg links (leg_geometry_from_model of the same model).
[[nodiscard]] BodyMassModel body_mass_from_model(const RobotModel& model, const LegGeometry& left,
                                                 const LegGeometry& right);

/// Whole-body centre of mass in the base frame B for the given leg angles. Allocation-free.
[[nodiscard]] Eigen::Vector3d centre_of_mass_B(const BodyMassModel& body, const LegGeometry& left,
                                               const LegAngles& q_left, const LegGeometry& right,
                                               const LegAngles& q_right);

}  // namespace bunnysim
