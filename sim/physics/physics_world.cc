#include "sim/physics/physics_world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>

#include "sim/core/error.h"
#include "sim/core/simulator.h"
#include "sim/physics/ode_scene.h"

namespace bunnysim {
namespace {

// ODE needs one process-wide initialisation; it holds no simulation state.
void init_ode_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
  });
}

Eigen::Isometry3d pose_of_body(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

void set_body_pose(dBodyID body, const Eigen::Isometry3d& X_WB) {
  const Eigen::Quaterniond q(X_WB.linear());
  const dQuaternion ode_q = {q.w(), q.x(), q.y(), q.z()};
  dBodySetPosition(body, X_WB.translation().x(), X_WB.translation().y(), X_WB.translation().z());
  dBodySetQuaternion(body, ode_q);
}

void to_ode_matrix(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      out[r * 4 + c] = R(r, c);
    out[r * 4 + 3] = 0.0;
  }
}

/// Places a geometry at `X_WG` (static) or at `X_BG` on `body`.
void place_geom(dGeomID geom, dBodyID body, const Eigen::Isometry3d& X) {
  dMatrix3 R;
  to_ode_matrix(X.linear(), R);
  if (body != nullptr) {
    dGeomSetBody(geom, body);
    dGeomSetOffsetPosition(geom, X.translation().x(), X.translation().y(), X.translation().z());
    dGeomSetOffsetRotation(geom, R);
  } else {
    dGeomSetPosition(geom, X.translation().x(), X.translation().y(), X.translation().z());
    dGeomSetRotation(geom, R);
  }
}

Eigen::Isometry3d yaw_pose(const Eigen::Vector3d& p, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p;
  return X;
}

Eigen::Isometry3d translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// Collision callback context.
struct CollideContext {
  OdeScene* scene;
  const ContactConfig* contact;
};

void near_callback(void* data, dGeomID g1, dGeomID g2) {
  auto* context = static_cast<CollideContext*>(data);
  dBodyID b1 = dGeomGetBody(g1);
  dBodyID b2 = dGeomGetBody(g2);
  if (b1 == nullptr && b2 == nullptr) return;  // static against static
  if (b1 == b2) return;                        // parts of one body
  // Self-collision is off between adjacent links: bodies joined by a joint.
  if (b1 != nullptr && b2 != nullptr && dAreConnectedExcluding(b1, b2, dJointTypeContact)) return;

  constexpr int kMaxContacts = 16;
  std::array<dContact, kMaxContacts> contacts{};
  const int wanted = std::min(kMaxContacts, context->contact->max_contacts_per_pair);
  const int count = dCollide(g1, g2, wanted, &contacts[0].geom, sizeof(dContact));
  if (count <= 0) return;
  const auto* o1 = static_cast<const GeomOwner*>(dGeomGetData(g1));
  const auto* o2 = static_cast<const GeomOwner*>(dGeomGetData(g2));
  const double rolling_arm = std::max(o1->rolling_arm_m, o2->rolling_arm_m);
  const ContactConfig& c = *context->contact;
  for (int i = 0; i < count; ++i) {
    dSurfaceParameters& s = contacts[i].surface;
    s.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    s.mu = c.friction_mu;
    s.soft_erp = c.soft_erp;
    s.soft_cfm = c.soft_cfm;
    if (c.bounce > 0.0) {
      s.mode |= dContactBounce;
      s.bounce = c.bounce;
      s.bounce_vel = c.bounce_min_velocity_m_s;
    }
    if (rolling_arm > 0.0) {
      // Rolling resistance: a moment of at most rho·N about the two tangent axes.
      s.mode |= dContactRolling;
      s.rho = rolling_arm;
      s.rho2 = rolling_arm;
      s.rhoN = 0.0;
    }
    dJointID joint =
        dJointCreateContact(context->scene->world, context->scene->contact_group, &contacts[i]);
    dJointAttach(joint, b1, b2);
  }
  context->scene->contact_count += count;
}

}  // namespace

OdeScene::OdeScene() {
  init_ode_once();
  world = dWorldCreate();
  space = dSimpleSpaceCreate(nullptr);
  contact_group = dJointGroupCreate(0);
}

OdeScene::~OdeScene() {
  for (dGeomID geom : geoms)
    dGeomDestroy(geom);
  for (dTriMeshDataID data : mesh_data)
    dGeomTriMeshDataDestroy(data);
  dJointGroupDestroy(contact_group);
  dSpaceDestroy(space);
  dWorldDestroy(world);  // destroys bodies and joints
}

namespace {

/// Creates the ODE geometry for `geometry` (not yet placed); nullptr for unsupported kinds.
dGeomID create_geom(OdeScene& scene, const RobotModel& model, const Geometry& geometry) {
  switch (geometry.kind) {
    case Geometry::Kind::kBox:
      return dCreateBox(scene.space, geometry.box_size_m.x(), geometry.box_size_m.y(),
                        geometry.box_size_m.z());
    case Geometry::Kind::kSphere:
      return dCreateSphere(scene.space, geometry.radius_m);
    case Geometry::Kind::kCylinder:
      return dCreateCylinder(scene.space, geometry.radius_m, geometry.length_m);
    case Geometry::Kind::kCapsule:
      return dCreateCapsule(scene.space, geometry.radius_m, geometry.length_m);
    case Geometry::Kind::kMesh: {
      // The model loaded each mesh once, scaled; ODE keeps pointers into it, and the model
      // outlives the world.
      const TriangleMesh& mesh = model.meshes().at(static_cast<std::size_t>(geometry.mesh_index));
      dTriMeshDataID data = dGeomTriMeshDataCreate();
      dGeomTriMeshDataBuildSingle(data, mesh.vertices_m.data(), sizeof(Eigen::Vector3f),
                                  static_cast<int>(mesh.vertices_m.size()), mesh.indices.data(),
                                  static_cast<int>(mesh.indices.size()), 3 * sizeof(std::uint32_t));
      scene.mesh_data.push_back(data);
      return dCreateTriMesh(scene.space, data, nullptr, nullptr, nullptr);
    }
  }
  return nullptr;
}

dGeomID add_geom(OdeScene& scene, dGeomID geom, GeomOwner owner) {
  scene.owners.push_back(std::make_unique<GeomOwner>(owner));
  dGeomSetData(geom, scene.owners.back().get());
  scene.geoms.push_back(geom);
  return geom;
}

Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

PhysicsWorld::PhysicsWorld(Simulator& sim, std::string name, const RobotModel& model,
                           PhysicsConfig config, std::vector<ObjectConfig> objects,
                           const RobotPlacement& placement)
    : Component(sim, std::move(name)),
      model_(model),
      config_(std::move(config)),
      objects_(std::move(objects)),
      ode_(std::make_unique<OdeScene>()),
      step_event_(*this, this->name() + ".step", Phase::kPhysics,
                  ClockDomain("physics", config_.step), [this](std::int64_t) { step(); }) {
  OdeScene& s = *ode_;
  s.ode_random_seed = static_cast<unsigned long>(rng().next_u64());

  // World parameters.
  dWorldSetGravity(s.world, config_.gravity_m_s2.x(), config_.gravity_m_s2.y(),
                   config_.gravity_m_s2.z());
  dWorldSetERP(s.world, config_.erp);
  dWorldSetCFM(s.world, config_.cfm);
  dWorldSetQuickStepNumIterations(s.world, config_.quickstep_iterations);
  dWorldSetQuickStepW(s.world, config_.quickstep_sor);
  dWorldSetAutoDisableFlag(s.world, 0);
  if (config_.ground_plane) {
    add_geom(s, dCreatePlane(s.space, 0, 0, 1, 0), {GeomOwner::Kind::kGround, -1, 0.0});
  }

  // Initial joint positions, and the link poses at zero and at those positions (model frame).
  const auto& movable = model_.movable_joints();
  std::vector<double> q0 = placement.joint_positions_rad;
  if (q0.empty()) q0.assign(movable.size(), 0.0);
  if (q0.size() != movable.size()) {
    fail("placement gives " + std::to_string(q0.size()) + " joint positions for " +
         std::to_string(movable.size()) + " movable joints");
  }
  const std::vector<Eigen::Isometry3d> X_MLzero = model_.link_poses();
  const std::vector<Eigen::Isometry3d> X_MLstart = model_.link_poses(q0);

  // The base pose in the world: given, or lowered onto the ground.
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.linear() = rpy_rotation(placement.roll_rad, placement.pitch_rad, placement.yaw_rad);
  X_WM.translation() = Eigen::Vector3d(placement.xy_m.x(), placement.xy_m.y(), 0.0);
  if (placement.base_z_given) {
    X_WM.translation().z() = placement.base_z_m;
  } else {
    std::vector<Eigen::Isometry3d> X_WL(X_MLstart.size());
    for (std::size_t i = 0; i < X_WL.size(); ++i)
      X_WL[i] = X_WM * X_MLstart[i];
    const Eigen::AlignedBox3d bounds = model_.collision_bounds(X_WL);
    if (!bounds.isEmpty()) {
      X_WM.translation().z() = placement.ground_clearance_m - bounds.min().z();
    }
  }

  // Bodies: one per group, at the group's centre of mass, axes of the group's root link.
  s.groups = group_links_by_fixed_joints(model_, s.link_to_group);
  s.X_WModel = X_WM;
  s.link_slot.assign(model_.links().size(), 0);
  for (const BodyGroup& group : s.groups) {
    for (std::size_t i = 0; i < group.links.size(); ++i) {
      s.link_slot[group.links[i]] = static_cast<int>(i);
    }
  }
  for (const BodyGroup& group : s.groups) {
    const Link& root = model_.links()[group.root_link];
    s.group_name.push_back(root.name);
    const bool fixed_to_world = group.root_link == model_.root_link() && root.name == "world";
    if (fixed_to_world) {
      s.group_body.push_back(nullptr);
      continue;
    }
    if (group.inertial.mass_kg <= 0.0) {
      fail("link '" + root.name + "' moves on a joint but it and the links fixed to it have no " +
           "mass; give it an <inertial>, or call the root link 'world' to fix it");
    }
    dBodyID body = dBodyCreate(s.world);
    dMass mass;
    const Eigen::Matrix3d& I = group.inertial.I_Cm_L;
    dMassSetParameters(&mass, group.inertial.mass_kg, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1),
                       I(0, 2), I(1, 2));
    if (dMassCheck(&mass) == 0) {
      fail("link '" + root.name + "': its combined mass properties are not physical");
    }
    dBodySetMass(body, &mass);
    set_body_pose(body, X_WM * X_MLzero[group.root_link] * translation(group.inertial.p_LCm));
    s.group_body.push_back(body);
  }

  // Collision geometry of every link, fixed on its group's body.
  for (int g = 0; g < static_cast<int>(s.groups.size()); ++g) {
    const BodyGroup& group = s.groups[g];
    const Eigen::Isometry3d X_BR = translation(-group.inertial.p_LCm);
    for (std::size_t i = 0; i < group.links.size(); ++i) {
      for (const CollisionElement& element : model_.links()[group.links[i]].collisions) {
        dGeomID geom = create_geom(s, model_, element.geometry);
        if (geom == nullptr) continue;
        add_geom(s, geom, {GeomOwner::Kind::kRobot, g, 0.0});
        if (s.group_body[g] != nullptr) {
          place_geom(geom, s.group_body[g], X_BR * group.X_RL[i] * element.X_LG);
        } else {
          place_geom(geom, nullptr,
                     X_WM * X_MLzero[group.root_link] * group.X_RL[i] * element.X_LG);
        }
      }
    }
  }

  // Joints, created at the zero configuration so that ODE's zero angle is the URDF's zero.
  for (const int j : movable) {
    const Joint& joint = model_.joints()[j];
    dBodyID child = s.group_body[s.link_to_group[joint.child_link]];
    dBodyID parent = s.group_body[s.link_to_group[joint.parent_link]];
    const Eigen::Isometry3d X_WJ = X_WM * X_MLzero[joint.parent_link] * joint.X_PJ;
    const Eigen::Vector3d axis_W = X_WJ.linear() * joint.axis_J;
    const Eigen::Vector3d& anchor_W = X_WJ.translation();
    dJointID id = nullptr;
    if (joint.type == Joint::Type::kPrismatic) {
      id = dJointCreateSlider(s.world, nullptr);
      dJointAttach(id, child, parent);
      dJointSetSliderAxis(id, axis_W.x(), axis_W.y(), axis_W.z());
    } else {
      id = dJointCreateHinge(s.world, nullptr);
      // Attached (child, parent): the angle grows as the child turns positively about the axis.
      dJointAttach(id, child, parent);
      dJointSetHingeAnchor(id, anchor_W.x(), anchor_W.y(), anchor_W.z());
      dJointSetHingeAxis(id, axis_W.x(), axis_W.y(), axis_W.z());
    }
    const bool slider = joint.type == Joint::Type::kPrismatic;
    const auto set_param = [id, slider](int param, double value) {
      if (slider) {
        dJointSetSliderParam(id, param, value);
      } else {
        dJointSetHingeParam(id, param, value);
      }
    };
    // ODE hinge stops must lie within (-pi, pi); wider limits are left to the actuator.
    if (joint.has_limits() && (slider || (joint.lower_rad > -M_PI && joint.upper_rad < M_PI))) {
      set_param(dParamLoStop, joint.lower_rad);
      set_param(dParamHiStop, joint.upper_rad);
      set_param(dParamStopERP, config_.erp);
      set_param(dParamStopCFM, config_.cfm);
    }
    set_param(dParamVel, 0.0);
    set_param(dParamFMax, 0.0);
    s.joint.push_back(id);
    s.joint_is_slider.push_back(slider);
  }

  // Move the bodies to the starting configuration; joint zero references stay as set.
  for (int g = 0; g < static_cast<int>(s.groups.size()); ++g) {
    if (s.group_body[g] == nullptr) continue;
    set_body_pose(s.group_body[g], X_WM * X_MLstart[s.groups[g].root_link] *
                                       translation(s.groups[g].inertial.p_LCm));
  }

  // Scene objects.
  for (int o = 0; o < static_cast<int>(objects_.size()); ++o) {
    const ObjectConfig& object = objects_[o];
    const Eigen::Isometry3d X_WO = yaw_pose(object.p_W_m, object.yaw_rad);
    s.object_static_pose.push_back(X_WO);
    const auto add_static = [&](dGeomID geom, const Eigen::Isometry3d& X_OG) {
      add_geom(s, geom, {GeomOwner::Kind::kObject, o, 0.0});
      place_geom(geom, nullptr, X_WO * X_OG);
    };
    if (!object.collides && object.kind != ObjectConfig::Kind::kBall) {
      s.object_body.push_back(nullptr);  // drawn only
      continue;
    }
    switch (object.kind) {
      case ObjectConfig::Kind::kBall: {
        dBodyID body = dBodyCreate(s.world);
        dMass mass;
        // A solid sphere: I = 2/5 m r².
        dMassSetSphereTotal(&mass, object.mass_kg, object.radius_m);
        dBodySetMass(body, &mass);
        set_body_pose(body, X_WO);
        dBodySetLinearVel(body, object.velocity_m_s.x(), object.velocity_m_s.y(),
                          object.velocity_m_s.z());
        dGeomID geom = dCreateSphere(s.space, object.radius_m);
        add_geom(s, geom,
                 {GeomOwner::Kind::kObject, o, object.rolling_resistance * object.radius_m});
        dGeomSetBody(geom, body);
        s.object_body.push_back(body);
        continue;
      }
      case ObjectConfig::Kind::kBox:
        add_static(dCreateBox(s.space, object.size_m.x(), object.size_m.y(), object.size_m.z()),
                   Eigen::Isometry3d::Identity());
        break;
      case ObjectConfig::Kind::kCylinder:
      case ObjectConfig::Kind::kPole:
        add_static(dCreateCylinder(s.space, object.radius_m, object.height_m),
                   translation(Eigen::Vector3d(0, 0, object.height_m / 2)));
        break;
      case ObjectConfig::Kind::kGoal: {
        // Opening faces the object's +x; posts on the goal line, the goal box behind it.
        const double r = object.post_radius_m;
        const double half_width = object.width_m / 2 + r;
        for (const double side : {-1.0, 1.0}) {
          add_static(dCreateCylinder(s.space, r, object.height_m),
                     translation(Eigen::Vector3d(0, side * half_width, object.height_m / 2)));
        }
        Eigen::Isometry3d X_OBar = translation(Eigen::Vector3d(0, 0, object.height_m + r));
        X_OBar.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
        add_static(dCreateCylinder(s.space, r, 2 * half_width + 2 * r), X_OBar);
        // Back and side walls (the net), thin boxes.
        const double wall = 0.01;
        add_static(dCreateBox(s.space, wall, 2 * half_width, object.height_m),
                   translation(Eigen::Vector3d(-object.depth_m, 0, object.height_m / 2)));
        for (const double side : {-1.0, 1.0}) {
          add_static(dCreateBox(s.space, object.depth_m, wall, object.height_m),
                     translation(Eigen::Vector3d(-object.depth_m / 2, side * half_width,
                                                 object.height_m / 2)));
        }
        break;
      }
    }
    s.object_body.push_back(nullptr);
  }

  // The carried base: kinematic from the start, at rest until base_motion.start.
  if (placement.base_motion.enabled) {
    dBodyID base = s.group_body[s.link_to_group[model_.root_link()]];
    if (base == nullptr) {
      fail(
          "robot.base_motion: the model's root link is fixed to the world (it is called "
          "'world'), so the robot cannot be carried");
    }
    base_motion_ = placement.base_motion;
    dBodySetKinematic(base);
    X_WBaseBody0_ = pose_of_body(base);
    place_kinematic_base(0);
  }

  actuators_.assign(movable.size(), nullptr);
  outputs_.assign(movable.size(), ActuatorOutput{});
  armature_kg_m2_.assign(movable.size(), 0.0);
  applied_torque_Nm_.assign(movable.size(), 0.0);
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::start() {
  step_event_.start_at_edge(1);
}

void PhysicsWorld::set_actuator(int movable_index, Actuator* actuator) {
  const auto i = static_cast<std::size_t>(movable_index);
  actuators_.at(i) = actuator;
  // Reflected inertia: I_B += ΔI_a · a_B a_Bᵀ, a_B the joint axis in the child body's frame.
  const double armature = actuator != nullptr ? actuator->reflected_inertia_kg_m2() : 0.0;
  const double delta = armature - armature_kg_m2_[i];
  const Joint& joint = model_.joints()[model_.movable_joints()[i]];
  dBodyID child = ode_->group_body[ode_->link_to_group[joint.child_link]];
  // A kinematic body has no mass to add to (setting one would make it dynamic again).
  if (delta == 0.0 || child == nullptr || dBodyIsKinematic(child) != 0) return;
  dVector3 axis_W;
  if (ode_->joint_is_slider[i]) {
    return;  // a prismatic joint's reflected mass is not modelled
  }
  dJointGetHingeAxis(ode_->joint[i], axis_W);
  const dReal* R = dBodyGetRotation(child);  // row-major 3x4
  Eigen::Matrix3d R_WB;
  R_WB << R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10];
  const Eigen::Vector3d a_B = R_WB.transpose() * Eigen::Vector3d(axis_W[0], axis_W[1], axis_W[2]);
  const Eigen::Matrix3d added = delta * a_B * a_B.transpose();
  dMass mass;
  dBodyGetMass(child, &mass);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      mass.I[r * 4 + c] += added(r, c);
  }
  dBodySetMass(child, &mass);
  armature_kg_m2_[i] = armature;
}

int PhysicsWorld::movable_joint_count() const {
  return static_cast<int>(ode_->joint.size());
}

JointState PhysicsWorld::joint_state(int i) const {
  dJointID id = ode_->joint[i];
  if (ode_->joint_is_slider[i]) {
    return {dJointGetSliderPosition(id), dJointGetSliderPositionRate(id)};
  }
  return {dJointGetHingeAngle(id), dJointGetHingeAngleRate(id)};
}

double PhysicsWorld::joint_torque_Nm(int i) const {
  return applied_torque_Nm_[i];
}

int PhysicsWorld::contact_count() const {
  return ode_->contact_count;
}

void PhysicsWorld::step() {
  OdeScene& s = *ode_;
  const double dt_s = seconds_from_ticks(config_.step);

  // Actuators: explicit torque now, implicit damping through the joint motor.
  std::vector<ActuatorOutput>& outputs = outputs_;
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    if (actuators_[i] == nullptr) continue;
    outputs[i] = actuators_[i]->update(joint_state(static_cast<int>(i)), dt_s);
    const ActuatorOutput& out = outputs[i];
    dJointID id = s.joint[i];
    const bool damped = out.damping_Nm_s_per_rad > 0.0 && out.damping_max_torque_Nm > 0.0;
    if (s.joint_is_slider[i]) {
      dJointAddSliderForce(id, out.torque_Nm);
      dJointSetSliderParam(id, dParamFMax, damped ? out.damping_max_torque_Nm : 0.0);
      if (damped) dJointSetSliderParam(id, dParamCFM, 1.0 / out.damping_Nm_s_per_rad);
    } else {
      dJointAddHingeTorque(id, out.torque_Nm);
      dJointSetHingeParam(id, dParamFMax, damped ? out.damping_max_torque_Nm : 0.0);
      if (damped) dJointSetHingeParam(id, dParamCFM, 1.0 / out.damping_Nm_s_per_rad);
    }
  }

  // Contacts, then the step, with this world's own ODE random seed.
  CollideContext context{&s, &config_.contact};
  s.contact_count = 0;
  dSpaceCollide(s.space, &context, &near_callback);
  dRandSetSeed(s.ode_random_seed);
  if (config_.solver == PhysicsConfig::Solver::kQuickStep && !exact_wanted()) {
    dWorldQuickStep(s.world, dt_s);
  } else {
    dWorldStep(s.world, dt_s);
    if (config_.solver == PhysicsConfig::Solver::kQuickStep) ++exact_steps_;
  }
  s.ode_random_seed = dRandGetSeed();
  dJointGroupEmpty(s.contact_group);
  ++steps_taken_;
  if (base_motion_.enabled) place_kinematic_base(steps_taken_);

  // What the actuators applied: explicit torque plus the damping at the new velocity.
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    const ActuatorOutput& out = outputs[i];
    double damping = 0.0;
    if (out.damping_Nm_s_per_rad > 0.0 && out.damping_max_torque_Nm > 0.0) {
      const double velocity = s.joint_is_slider[i] ? dJointGetSliderPositionRate(s.joint[i])
                                                   : dJointGetHingeAngleRate(s.joint[i]);
      damping = std::clamp(-out.damping_Nm_s_per_rad * velocity, -out.damping_max_torque_Nm,
                           out.damping_max_torque_Nm);
    }
    applied_torque_Nm_[i] = out.torque_Nm + damping;
  }
  check_divergence();
}

bool PhysicsWorld::exact_wanted() {
  if (!(config_.exact_above_rad_s > 0.0)) return false;
  // The state at the start of the step: any robot body turning faster than the threshold starts
  // (or extends) a stretch of exact steps.
  const double limit_sq = config_.exact_above_rad_s * config_.exact_above_rad_s;
  for (dBodyID body : ode_->group_body) {
    if (body == nullptr) continue;
    const dReal* w = dBodyGetAngularVel(body);
    if (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > limit_sq) {
      const std::int64_t hold_steps = (config_.exact_hold + config_.step - 1) / config_.step;
      exact_until_step_ = steps_taken_ + 1 + hold_steps;
      break;
    }
  }
  return steps_taken_ < exact_until_step_;
}

void PhysicsWorld::place_kinematic_base(std::int64_t steps) {
  dBodyID base = ode_->group_body[ode_->link_to_group[model_.root_link()]];
  const Tick t = steps * config_.step;
  // On the path exactly, whatever ODE's integration of the kinematic body did.
  Eigen::Isometry3d X_WB = X_WBaseBody0_;
  X_WB.translation() += base_motion_.displacement_m(t);
  set_body_pose(base, X_WB);
  // The velocity that takes it along the path over the next step (v inside [start, stop), a
  // fraction of it in a step that holds start or stop, zero outside), and the one it had over
  // the last step.
  const Eigen::Vector3d v_W = base_motion_.mean_velocity_m_s(t, t + config_.step);
  const Eigen::Vector3d v_last_W =
      steps == 0 ? Eigen::Vector3d::Zero() : base_motion_.mean_velocity_m_s(t - config_.step, t);
  dBodySetLinearVel(base, v_W.x(), v_W.y(), v_W.z());
  dBodySetAngularVel(base, 0.0, 0.0, 0.0);
  // A change of the trolley's velocity is given to the whole robot at once: every body gets the
  // same change of linear velocity, which leaves every joint's rate as it was. Through the joints
  // alone it would be an impulse that a quick-step solve resolves only in part, leaving the
  // joints' constraints violated for a while (the eyes rolled by 0.2° at 0.15 m/s).
  const Eigen::Vector3d change_W = v_W - v_last_W;
  if (change_W.isZero(0.0)) return;
  for (dBodyID body : ode_->group_body) {
    if (body == nullptr || body == base) continue;
    const dReal* v = dBodyGetLinearVel(body);
    dBodySetLinearVel(body, v[0] + change_W.x(), v[1] + change_W.y(), v[2] + change_W.z());
  }
}

void PhysicsWorld::check_divergence() const {
  const OdeScene& s = *ode_;
  const auto check = [this](dBodyID body, const std::string& what) {
    const dReal* p = dBodyGetPosition(body);
    const dReal* v = dBodyGetLinearVel(body);
    const dReal* w = dBodyGetAngularVel(body);
    const Eigen::Vector3d position(p[0], p[1], p[2]);
    const Eigen::Vector3d velocity(v[0], v[1], v[2]);
    const Eigen::Vector3d angular(w[0], w[1], w[2]);
    if (!position.allFinite() || !velocity.allFinite() || !angular.allFinite()) {
      fail("physics diverged: " + what + " has a non-finite position or velocity");
    }
    if (velocity.norm() > config_.max_linear_speed_m_s) {
      fail("physics diverged: " + what + " moves at " + std::to_string(velocity.norm()) +
           " m/s (limit physics.max_linear_speed_m_s = " +
           std::to_string(config_.max_linear_speed_m_s) + ")");
    }
    if (angular.norm() > config_.max_angular_speed_rad_s) {
      fail("physics diverged: " + what + " spins at " + std::to_string(angular.norm()) +
           " rad/s (limit physics.max_angular_speed_rad_s = " +
           std::to_string(config_.max_angular_speed_rad_s) + ")");
    }
  };
  for (std::size_t g = 0; g < s.group_body.size(); ++g) {
    if (s.group_body[g] != nullptr) check(s.group_body[g], "body '" + s.group_name[g] + "'");
  }
  for (std::size_t o = 0; o < s.object_body.size(); ++o) {
    if (s.object_body[o] != nullptr) check(s.object_body[o], "object '" + objects_[o].name + "'");
  }
}

Eigen::Isometry3d PhysicsWorld::X_WL(int link) const {
  const OdeScene& s = *ode_;
  const int g = s.link_to_group[link];
  const BodyGroup& group = s.groups[g];
  const Eigen::Isometry3d& X_RL = group.X_RL[s.link_slot[link]];
  if (s.group_body[g] == nullptr) return s.X_WModel * X_RL;  // a root fixed to the world
  return pose_of_body(s.group_body[g]) * translation(-group.inertial.p_LCm) * X_RL;
}

Twist PhysicsWorld::link_twist(int link) const {
  const OdeScene& s = *ode_;
  dBodyID body = s.group_body[s.link_to_group[link]];
  if (body == nullptr) return {};
  const Eigen::Vector3d p = X_WL(link).translation();
  dVector3 v;
  dBodyGetPointVel(body, p.x(), p.y(), p.z(), v);
  const dReal* w = dBodyGetAngularVel(body);
  return {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(w[0], w[1], w[2])};
}

Eigen::Isometry3d PhysicsWorld::X_WObject(int index) const {
  dBodyID body = ode_->object_body[index];
  return body == nullptr ? ode_->object_static_pose[index] : pose_of_body(body);
}

Twist PhysicsWorld::object_twist(int index) const {
  dBodyID body = ode_->object_body[index];
  if (body == nullptr) return {};
  const dReal* v = dBodyGetLinearVel(body);
  const dReal* w = dBodyGetAngularVel(body);
  return {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(w[0], w[1], w[2])};
}

Eigen::Vector3d PhysicsWorld::p_WRobotCm() const {
  const OdeScene& s = *ode_;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double mass = 0.0;
  for (std::size_t g = 0; g < s.groups.size(); ++g) {
    if (s.group_body[g] == nullptr) continue;
    const dReal* p = dBodyGetPosition(s.group_body[g]);
    weighted += s.groups[g].inertial.mass_kg * Eigen::Vector3d(p[0], p[1], p[2]);
    mass += s.groups[g].inertial.mass_kg;
  }
  return mass > 0.0 ? Eigen::Vector3d(weighted / mass) : Eigen::Vector3d::Zero();
}

}  // namespace bunnysim
