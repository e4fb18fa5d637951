// Physics against analytic results; each test names its formula.
#include "sim/physics/physics_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/actuators/pd_actuator.h"
#include "sim/core/error.h"
#include "sim/core/simulator.h"

namespace bunnysim {
namespace {

constexpr double kG = 9.80665;

RobotModel parse(const std::string& urdf) {
  return RobotModel::parse(urdf, "inline.urdf", ".");
}

// One free 1 kg box.
const char* const kFreeBox = R"(<robot name="box"><link name="box"><inertial><mass value="1"/>
  <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>)";

// A pendulum: a sphere bob (m = 1 kg, r = 0.02 m) 0.5 m below a pivot about y, on a fixed world.
const char* const kPendulum = R"(<robot name="pendulum">
  <link name="world"/>
  <link name="bob"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.00016" iyy="0.00016" izz="0.00016" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="pivot" type="continuous"><parent link="world"/><child link="bob"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/></joint></robot>)";

// A three-link arm on a fixed world, for checking ODE's poses against forward kinematics.
const char* const kArm = R"(<robot name="arm">
  <link name="world"/>
  <link name="a"><inertial><origin xyz="0 0 0.1"/><mass value="0.3"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.1 0 0"/><mass value="0.2"/>
    <inertia ixx="0.0001" iyy="0.0008" izz="0.0008" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="c"><inertial><origin xyz="0 0 0.05"/><mass value="0.1"/>
    <inertia ixx="0.0001" iyy="0.0001" izz="0.00005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="world"/><child link="a"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="5" velocity="5"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.2" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="5" velocity="5"/></joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="5" velocity="5"/>
  </joint></robot>)";

// A 0.1 m cube whose collision geometry is a triangle mesh (the unit cube STL scaled by 0.1).
std::string mesh_cube_urdf() {
  return std::string(R"(<robot name="mesh_cube"><link name="cube"><inertial><mass value="0.5"/>
  <inertia ixx="0.0008" iyy="0.0008" izz="0.0008" ixy="0" ixz="0" iyz="0"/></inertial>
  <collision><geometry><mesh filename=")") +
         BUNNYSIM_SOURCE_DIR + R"(/tests/data/urdf/meshes/unit_cube.stl" scale="0.1 0.1 0.1"/>
  </geometry></collision></link></robot>)";
}

PhysicsConfig no_ground() {
  PhysicsConfig config;
  config.ground_plane = false;
  return config;
}

// Free fall: z(t) = z0 − g t²/2. After 1 s: 4.903 m below the start, within 0.5 %.
TEST(PhysicsWorldTest, FreeFallAfterOneSecond) {
  const RobotModel model = parse(kFreeBox);
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.base_z_m = 10.0;
  auto& world =
      sim.add<PhysicsWorld>("physics", model, no_ground(), std::vector<ObjectConfig>{}, placement);
  world.start();
  sim.run_until(kTicksPerSecond);
  EXPECT_EQ(world.steps_taken(), 1000);
  const double fallen_m = 10.0 - world.X_WBase().translation().z();
  EXPECT_NEAR(fallen_m, 0.5 * kG, 0.005 * 0.5 * kG);
  EXPECT_NEAR(world.link_twist(0).v_W_m_s.z(), -kG, 0.005 * kG);
}

// Physical pendulum, small amplitude: T = 2π √(I_O / (m g d)), I_O = m d² + (2/5) m r², within 1 %.
TEST(PhysicsWorldTest, PendulumPeriod) {
  const RobotModel model = parse(kPendulum);
  PhysicsConfig config = no_ground();
  config.step = kTicksPerMillisecond / 2;
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.joint_positions_rad = {0.05};
  auto& world =
      sim.add<PhysicsWorld>("physics", model, config, std::vector<ObjectConfig>{}, placement);
  world.start();
  // Times of downward zero crossings of the angle, interpolated linearly.
  std::vector<double> crossings_s;
  double previous = world.joint_state(0).position_rad;
  for (int i = 1; i <= 20000 && crossings_s.size() < 6; ++i) {
    sim.run_until(i * config.step);
    const double angle = world.joint_state(0).position_rad;
    if (previous > 0.0 && angle <= 0.0) {
      const double t = seconds_from_ticks(sim.now());
      crossings_s.push_back(t - 0.0005 * angle / (angle - previous));
    }
    previous = angle;
  }
  ASSERT_EQ(crossings_s.size(), 6U);
  const double measured_s = (crossings_s.back() - crossings_s.front()) / 5.0;
  const double m = 1.0;
  const double d = 0.5;
  const double i_pivot = m * d * d + 0.4 * m * 0.02 * 0.02;
  const double expected_s = 2.0 * M_PI * std::sqrt(i_pivot / (m * kG * d));
  EXPECT_NEAR(measured_s, expected_s, 0.01 * expected_s);
}

// A reflected rotor inertia (armature) I_a adds to the pendulum's inertia about its pivot:
// T = 2π √((I_O + I_a) / (m g d)), within 1 %.
class PassiveWithArmature : public Actuator {
 public:
  ActuatorOutput update(const JointState& /*state*/, double /*dt_s*/) override { return {}; }
  [[nodiscard]] double reflected_inertia_kg_m2() const override { return 0.25; }
};

TEST(PhysicsWorldTest, ReflectedInertiaLengthensThePendulumPeriod) {
  const RobotModel model = parse(kPendulum);
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.joint_positions_rad = {0.05};
  auto& world =
      sim.add<PhysicsWorld>("physics", model, no_ground(), std::vector<ObjectConfig>{}, placement);
  PassiveWithArmature armature;
  world.set_actuator(0, &armature);
  world.set_actuator(0, &armature);  // attaching again must not add it twice
  world.start();
  std::vector<double> crossings_s;
  double previous = world.joint_state(0).position_rad;
  for (int i = 1; i <= 20000 && crossings_s.size() < 4; ++i) {
    sim.run_until(i * kTicksPerMillisecond);
    const double angle = world.joint_state(0).position_rad;
    if (previous > 0.0 && angle <= 0.0) {
      crossings_s.push_back(seconds_from_ticks(sim.now()) - 0.001 * angle / (angle - previous));
    }
    previous = angle;
  }
  ASSERT_EQ(crossings_s.size(), 4U);
  const double measured_s = (crossings_s.back() - crossings_s.front()) / 3.0;
  const double i_pivot = 0.25 + 0.4 * 0.02 * 0.02 + 0.25;
  const double expected_s = 2.0 * M_PI * std::sqrt(i_pivot / (1.0 * kG * 0.5));
  EXPECT_NEAR(measured_s, expected_s, 0.01 * expected_s);
}

// Quick-step hands a step to the exact solver while a robot body turns faster than
// exact_above_rad_s (and for exact_hold after). A pendulum released at 1.5 rad swings through
// the bottom at 6–7 rad/s (6.0 by energy conservation, d = 0.5 m; ODE's integration gains
// energy on so wide a swing) and turns slowly elsewhere: a 10 rad/s threshold is never crossed, a
// 5 rad/s one near the bottom of every pass, five in 4 s (period about 1.64 s).
TEST(PhysicsWorldTest, QuickStepHandsFastStepsToTheExactSolver) {
  const RobotModel model = parse(kPendulum);
  const auto exact_steps_in_4s = [&model](double above_rad_s, Tick hold) {
    Simulator sim(1);
    PhysicsConfig config = no_ground();
    config.exact_above_rad_s = above_rad_s;
    config.exact_hold = hold;
    RobotPlacement placement;
    placement.base_z_given = true;
    placement.joint_positions_rad = {1.5};
    auto& world =
        sim.add<PhysicsWorld>("physics", model, config, std::vector<ObjectConfig>{}, placement);
    world.start();
    double peak_rad_s = 0.0;
    for (int i = 1; i <= 4000; ++i) {
      sim.run_until(i * kTicksPerMillisecond);
      peak_rad_s = std::max(peak_rad_s, std::abs(world.joint_state(0).velocity_rad_s));
    }
    EXPECT_GT(peak_rad_s, 5.5);
    EXPECT_LT(peak_rad_s, 9.0);
    return world.exact_steps();
  };
  EXPECT_EQ(exact_steps_in_4s(10.0, 0), 0);
  const std::int64_t fast = exact_steps_in_4s(5.0, 0);
  EXPECT_GT(fast, 0);
  EXPECT_LT(fast, 4000 / 2);  // only near the bottom of each swing
  // Held 50 ms after each fast step: more steps, at least 50 per pass.
  const std::int64_t held = exact_steps_in_4s(5.0, 50 * kTicksPerMillisecond);
  EXPECT_GT(held, fast);
  EXPECT_GE(held, 5 * 50);
  EXPECT_EQ(exact_steps_in_4s(0.0, 50 * kTicksPerMillisecond), 0);  // 0: never
}

// A constant torque τ against implicit damping b on inertia I: ω(t) = (τ/b)(1 − e^(−b t / I)).
class ConstantTorqueDamper : public Actuator {
 public:
  ActuatorOutput update(const JointState& /*state*/, double /*dt_s*/) override {
    return {0.02, 0.01, 1.0};
  }
};

TEST(PhysicsWorldTest, ImplicitDampingReachesTerminalVelocity) {
  const RobotModel model = parse(kPendulum);
  PhysicsConfig config = no_ground();
  config.gravity_m_s2.setZero();
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  auto& world =
      sim.add<PhysicsWorld>("physics", model, config, std::vector<ObjectConfig>{}, placement);
  ConstantTorqueDamper actuator;
  world.set_actuator(0, &actuator);
  world.start();
  const double inertia = 1.0 * 0.25 + 0.00016;
  const double tau = 0.02;
  const double b = 0.01;
  const double time_constant_s = inertia / b;  // 25 s
  sim.run_until(ticks_from_seconds(time_constant_s));
  EXPECT_NEAR(world.joint_state(0).velocity_rad_s, (tau / b) * (1 - std::exp(-1.0)),
              0.01 * tau / b);
  sim.run_until(ticks_from_seconds(8 * time_constant_s));
  EXPECT_NEAR(world.joint_state(0).velocity_rad_s, tau / b, 0.005 * tau / b);
  // The damper is stiff relative to a light link but stays stable: b·dt/I_eye ≫ 2 would blow up
  // an explicit damper; the implicit one is exercised by the bunny's eyes in the stand test.
}

// A ball rolling on the ground with rolling resistance C_rr (moment C_rr·N·r opposing rolling):
// m a = f, I α = −f r − C_rr m g r, a = α r ⇒ a = −C_rr g m r² / (m r² + I) = −(5/7) C_rr g for a
// solid sphere (I = 2/5 m r²).
TEST(PhysicsWorldTest, BallDecelerationMatchesRollingResistance) {
  const RobotModel model = parse(kFreeBox);
  ObjectConfig ball;
  ball.name = "ball";
  ball.kind = ObjectConfig::Kind::kBall;
  ball.radius_m = 0.0325;
  ball.mass_kg = 0.05;
  ball.rolling_resistance = 0.05;
  ball.p_W_m = Eigen::Vector3d(0, 0, ball.radius_m);
  ball.velocity_m_s = Eigen::Vector3d(1.5, 0, 0);
  Simulator sim(1);
  RobotPlacement placement;  // the box sits on the ground far away
  placement.xy_m = Eigen::Vector2d(-5, 0);
  auto& world = sim.add<PhysicsWorld>("physics", model, PhysicsConfig{},
                                      std::vector<ObjectConfig>{ball}, placement);
  world.start();
  // The ball starts sliding; friction makes it roll within a few ms (v → 5/7 v0). Measure after.
  sim.run_until(ticks_from_seconds(0.5));
  const double v1 = world.object_twist(0).v_W_m_s.x();
  sim.run_until(ticks_from_seconds(1.5));
  const double v2 = world.object_twist(0).v_W_m_s.x();
  ASSERT_GT(v2, 0.0) << "the ball stopped before the measurement ended";
  const double measured = (v1 - v2) / 1.0;
  const double expected = 5.0 / 7.0 * ball.rolling_resistance * kG;
  EXPECT_NEAR(measured, expected, 0.03 * expected);
  // Rolling without slipping: v = ω r.
  EXPECT_NEAR(world.object_twist(0).w_W_rad_s.y() * ball.radius_m, v2, 0.01 * v2);
}

// ODE's body poses agree with the model's forward kinematics at ODE's joint angles.
TEST(PhysicsWorldTest, BodyPosesMatchForwardKinematics) {
  const RobotModel model = parse(kArm);
  Simulator sim(3);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.joint_positions_rad = {0.4, -0.7, 0.9};
  auto& world = sim.add<PhysicsWorld>("physics", model, PhysicsConfig{},
                                      std::vector<ObjectConfig>{}, placement);
  PdActuator a1(2.0, 0.05, 5.0, -1.0);
  PdActuator a2(2.0, 0.05, 5.0, 1.2);
  PdActuator a3(1.0, 0.02, 5.0, -0.5);
  world.set_actuator(0, &a1);
  world.set_actuator(1, &a2);
  world.set_actuator(2, &a3);
  // At the start, before any step.
  const auto check = [&](const char* when) {
    std::vector<double> q;
    for (int i = 0; i < 3; ++i)
      q.push_back(world.joint_state(i).position_rad);
    const auto X_ML = model.link_poses(q);
    for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
      const Eigen::Isometry3d X_WL = world.X_WL(l);
      EXPECT_LT((X_WL.translation() - X_ML[l].translation()).norm(), 1e-4)
          << when << ", link " << model.links()[l].name;
      EXPECT_LT((X_WL.linear() - X_ML[l].linear()).norm(), 1e-3)
          << when << ", link " << model.links()[l].name;
    }
  };
  EXPECT_NEAR(world.joint_state(1).position_rad, -0.7, 1e-9);
  check("at the start");
  world.start();
  sim.run_until(ticks_from_seconds(0.5));
  check("after 0.5 s of motion");
  // PD targets reached (gravity on j2 and j3 leaves a small offset).
  sim.run_until(ticks_from_seconds(5.0));
  EXPECT_NEAR(world.joint_state(0).position_rad, -1.0, 0.02);
}

TEST(PhysicsWorldTest, DivergenceIsReportedWithBodyAndTime) {
  const RobotModel model = parse(kFreeBox);
  ObjectConfig ball;
  ball.name = "cannonball";
  ball.kind = ObjectConfig::Kind::kBall;
  ball.mass_kg = 0.05;
  ball.p_W_m = Eigen::Vector3d(0, 0, 1);
  ball.velocity_m_s = Eigen::Vector3d(0, 0, 99.99);
  Simulator sim(1);
  RobotPlacement placement;
  placement.xy_m = Eigen::Vector2d(-5, 0);
  PhysicsConfig config;
  config.gravity_m_s2 = Eigen::Vector3d(0, 0, 9.80665);  // falls upwards, past the speed limit
  auto& world =
      sim.add<PhysicsWorld>("physics", model, config, std::vector<ObjectConfig>{ball}, placement);
  world.start();
  try {
    sim.run_until(kTicksPerSecond);
    FAIL() << "divergence not detected";
  } catch (const SimError& error) {
    EXPECT_EQ(error.context().component, "physics");
    ASSERT_TRUE(error.context().sim_time.has_value());
    // 99.99 m/s + g t > 100 m/s after t ≈ 1.02 ms: the second step.
    EXPECT_EQ(*error.context().sim_time, 2 * kTicksPerMillisecond);
    EXPECT_NE(error.message().find("object 'cannonball'"), std::string::npos) << error.what();
  }
}

// Mesh collision (assimp -> ODE trimesh): a 0.1 m mesh cube dropped onto the ground comes to rest
// with its centre half an edge above it, z = 0.05 m (less the contact softness, < 1 mm).
TEST(PhysicsWorldTest, MeshCollisionRestsOnTheGround) {
  const RobotModel model = parse(mesh_cube_urdf());
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.base_z_m = 0.2;
  auto& world = sim.add<PhysicsWorld>("physics", model, PhysicsConfig{},
                                      std::vector<ObjectConfig>{}, placement);
  world.start();
  sim.run_until(ticks_from_seconds(1.5));
  EXPECT_NEAR(world.X_WBase().translation().z(), 0.05, 0.001);
  EXPECT_LT(world.link_twist(0).v_W_m_s.norm(), 1e-3);
  EXPECT_GT(world.contact_count(), 0);
}

// Static goal geometry: a ball rolled into the goal mouth is stopped by the back wall of the net,
// and a ball rolled at a post does not pass through it.
TEST(PhysicsWorldTest, GoalStopsTheBall) {
  const RobotModel model = parse(kFreeBox);
  ObjectConfig goal;
  goal.name = "goal";
  goal.kind = ObjectConfig::Kind::kGoal;
  goal.p_W_m = Eigen::Vector3d(1.0, 0, 0);
  goal.yaw_rad = M_PI;  // the mouth faces -x, the net spans x in [1, 1.4]
  goal.width_m = 1.6;
  goal.height_m = 0.9;
  goal.depth_m = 0.4;
  goal.post_radius_m = 0.05;
  std::vector<ObjectConfig> objects{goal};
  for (const double y : {0.0, 0.85}) {  // into the mouth; straight at the left post
    ObjectConfig ball;
    ball.name = y == 0.0 ? "into_mouth" : "at_post";
    ball.kind = ObjectConfig::Kind::kBall;
    ball.radius_m = 0.0325;
    ball.mass_kg = 0.057;
    ball.p_W_m = Eigen::Vector3d(0, y, ball.radius_m);
    ball.velocity_m_s = Eigen::Vector3d(3.0, 0, 0);
    objects.push_back(ball);
  }
  Simulator sim(1);
  RobotPlacement placement;
  placement.xy_m = Eigen::Vector2d(-5, 0);
  auto& world = sim.add<PhysicsWorld>("physics", model, PhysicsConfig{}, objects, placement);
  world.start();
  double max_x_mouth = 0.0;
  double max_x_post = 0.0;
  for (int i = 1; i <= 200; ++i) {
    sim.run_until(i * 10 * kTicksPerMillisecond);
    max_x_mouth = std::max(max_x_mouth, world.X_WObject(1).translation().x());
    max_x_post = std::max(max_x_post, world.X_WObject(2).translation().x());
  }
  EXPECT_GT(max_x_mouth, 1.2) << "the ball should enter the goal";
  EXPECT_LT(max_x_mouth, 1.4 - 0.0325 + 0.002) << "the ball went through the net";
  EXPECT_LT(max_x_post, 1.0 - 0.05 - 0.0325 + 0.002) << "the ball went through the post";
}

// Two worlds stepped alternately in one process give identical results (each keeps its own
// ODE random seed for the quick-step solver).
TEST(PhysicsWorldTest, TwoWorldsInOneProcessAreIdentical) {
  const RobotModel model = parse(kArm);
  std::vector<ObjectConfig> balls;
  for (int i = 0; i < 4; ++i) {
    ObjectConfig ball;
    ball.name = "ball" + std::to_string(i);
    ball.kind = ObjectConfig::Kind::kBall;
    ball.mass_kg = 0.1;
    ball.radius_m = 0.05;
    ball.p_W_m = Eigen::Vector3d(0.1 * i, 0.05 * i, 0.3 + 0.2 * i);
    balls.push_back(ball);
  }
  RobotPlacement placement;
  placement.base_z_given = true;
  Simulator sim_a(9);
  Simulator sim_b(9);
  auto& a = sim_a.add<PhysicsWorld>("physics", model, PhysicsConfig{}, balls, placement);
  auto& b = sim_b.add<PhysicsWorld>("physics", model, PhysicsConfig{}, balls, placement);
  a.start();
  b.start();
  for (int i = 1; i <= 1000; ++i) {
    sim_a.run_until(i * kTicksPerMillisecond);
    sim_b.run_until(i * kTicksPerMillisecond);
  }
  for (int o = 0; o < 4; ++o) {
    EXPECT_EQ(a.X_WObject(o).translation(), b.X_WObject(o).translation());
  }
  EXPECT_EQ(a.joint_state(1).position_rad, b.joint_state(1).position_rad);
}

}  // namespace
}  // namespace bunnysim

namespace bunnysim {
namespace {

// A free 1 kg base with a passive pendulum (1 kg bob 0.5 m below a pivot about y).
const char* const kCarriedPendulum = R"(<robot name="carried">
  <link name="base"><inertial><mass value="1"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="bob"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.00016" iyy="0.00016" izz="0.00016" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="pivot" type="continuous"><parent link="base"/><child link="bob"/>
    <axis xyz="0 1 0"/></joint></robot>)";

// robot.base_motion: the base is kinematic. It does not fall; it is at rest until start, moves by
// v·(t − start) (exactly, to rounding) until stop and rests after; its twist is v while moving.
// The velocity changes at start and stop are given to the whole robot, so the pendulum does not
// swing (through the pivot alone it would: a small-angle estimate of the amplitude is
// Δv / (L·√(g/L)) = 0.23 rad for Δv = 0.5 m/s, L = 0.5 m; 0.29 rad measured without it).
TEST(PhysicsWorldTest, CarriedBaseFollowsItsPathAndDoesNotShakeWhatHangsOnIt) {
  const RobotModel model = parse(kCarriedPendulum);
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.base_z_m = 1.0;
  placement.base_motion.enabled = true;
  placement.base_motion.velocity_W_m_s = Eigen::Vector3d(0.4, -0.3, 0.0);  // 0.5 m/s
  placement.base_motion.start = 200 * kTicksPerMillisecond + kTicksPerMillisecond / 2;
  placement.base_motion.stop = 1200 * kTicksPerMillisecond;
  auto& world =
      sim.add<PhysicsWorld>("physics", model, no_ground(), std::vector<ObjectConfig>{}, placement);
  world.start();
  const Eigen::Vector3d p0 = world.X_WBase().translation();
  EXPECT_EQ(p0, Eigen::Vector3d(0, 0, 1));
  double worst_m = 0.0;
  double worst_swing_rad = 0.0;
  for (int ms = 1; ms <= 1500; ++ms) {
    sim.run_until(ms * kTicksPerMillisecond);
    const Tick t = sim.now();
    const Eigen::Vector3d expected = p0 + placement.base_motion.displacement_m(t);
    worst_m = std::max(worst_m, (world.X_WBase().translation() - expected).norm());
    EXPECT_TRUE(world.X_WBase().linear().isIdentity(1e-12)) << ms;
    worst_swing_rad = std::max(worst_swing_rad, std::fabs(world.joint_state(0).position_rad));
    const Eigen::Vector3d v = world.link_twist(model.root_link()).v_W_m_s;
    if (ms == 100 || ms == 1300) {
      EXPECT_EQ(v.norm(), 0.0) << ms;
    }
    if (ms == 700) {
      EXPECT_EQ(v, placement.base_motion.velocity_W_m_s);  // exactly, not to rounding
    }
  }
  EXPECT_LT(worst_m, 1e-12);
  EXPECT_LT(worst_swing_rad, 1e-6);
  // 0.5 m/s for 0.9995 s.
  EXPECT_NEAR((world.X_WBase().translation() - p0).norm(), 0.5 * 0.9995, 1e-12);
}

// A root fixed to the world cannot be carried.
TEST(PhysicsWorldTest, ABaseFixedToTheWorldCannotBeCarried) {
  const RobotModel model = parse(kPendulum);
  Simulator sim(1);
  RobotPlacement placement;
  placement.base_z_given = true;
  placement.base_motion.enabled = true;
  try {
    sim.add<PhysicsWorld>("physics", model, no_ground(), std::vector<ObjectConfig>{}, placement);
    FAIL() << "expected a SimError";
  } catch (const SimError& error) {
    EXPECT_NE(error.message().find("robot.base_motion"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace bunnysim
