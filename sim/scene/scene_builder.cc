#include "sim/scene/scene_builder.h"

#include <algorithm>
#include <cmath>

#include "sim/actuators/ax12_servo.h"
#include "sim/actuators/servo_mapping.h"
#include "sim/actuators/titch44_servo.h"
#include "sim/bus/ax12_firmware.h"
#include "sim/core/error.h"
#include "sim/scene/servo_bank.h"

namespace bunnysim {
namespace {

std::string degrees_text(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", rad * 180.0 / M_PI);
  return text;
}

/// The PD stand-in of one joint. The scene's gains are those of a 1.5 N·m joint (an AX-12+);
/// each joint's gains scale with its torque bound, as a servo's stiffness does with its strength,
/// so a 0.098 N·m micro servo on a 5 g eye is not driven as hard as a knee.
std::unique_ptr<Actuator> make_pd(const Scene& scene, const Joint& joint, double target_rad) {
  const double max_torque_Nm = scene.robot.pd.max_torque_Nm > 0.0 ? scene.robot.pd.max_torque_Nm
                               : joint.effort_limit > 0.0         ? joint.effort_limit
                                                                  : kPdReferenceTorqueNm;
  const double scale = max_torque_Nm / kPdReferenceTorqueNm;
  return std::make_unique<PdActuator>(scale * scene.robot.pd.kp_Nm_per_rad,
                                      scale * scene.robot.pd.kd_Nm_s_per_rad, max_torque_Nm,
                                      target_rad);
}

/// Pulse width (µs) that holds a Titch44 at servo angle `angle_rad` (the inverse of its map).
double titch44_pulse_for_angle_us(const Titch44Parameters& params, double angle_rad) {
  const double span_us = params.pulse_at_max_angle_us - params.pulse_at_min_angle_us;
  return params.pulse_at_min_angle_us + (angle_rad + M_PI / 2) / M_PI * span_us;
}

/// One actuator per movable joint: PD stand-ins, or (robot.actuation: servos) the AX-12+ models
/// behind their firmware on the Dynamixel bus, the Titch44 models holding their starting pulse
/// (until the FPGA's PWM drives them), and the standing controller on the bus.
void attach_actuators(const Scene& scene, const std::vector<double>& q0, BuiltScene& built) {
  const RobotModel& model = built.model;
  Simulator& sim = *built.sim;
  const auto& movable = model.movable_joints();
  const bool servos = scene.robot.actuation == RobotConfig::Actuation::kServos;
  std::vector<ServoBank::Pair> pairs;
  StandingControllerConfig stand;
  if (servos) built.bus = &sim.add<DynamixelBus>("dxl_bus");
  for (std::size_t i = 0; i < movable.size(); ++i) {
    const Joint& joint = model.joints()[movable[i]];
    const ActuatorSpec spec = joint.actuator.value_or(ActuatorSpec{});
    const JointMapping mapping = JointMapping::from_spec(spec);
    if (servos && spec.type == ActuatorSpec::Type::kAx12a) {
      Ax12FirmwareConfig config;
      config.id = static_cast<std::uint8_t>(spec.bus_id);
      auto& firmware = sim.add<Ax12Firmware>("ax12_" + joint.name, *built.bus, config);
      auto servo = std::make_unique<Ax12Servo>(Ax12Parameters{}, mapping);
      servo->set_supply(scene.robot.supply_voltage_V, scene.robot.supply_resistance_ohm);
      pairs.push_back({&firmware, servo.get()});
      stand.goal_positions.push_back(
          {config.id, ax12_position_from_angle(mapping.servo_angle_rad(q0[i]))});
      built.actuators.push_back(std::move(servo));
    } else if (servos && spec.type == ActuatorSpec::Type::kTitch44) {
      auto servo = std::make_unique<Titch44Servo>(Titch44Parameters{}, mapping);
      servo->set_pulse_width_us(
          titch44_pulse_for_angle_us(servo->parameters(), mapping.servo_angle_rad(q0[i])));
      if (spec.pwm_channel >= 0 && spec.pwm_channel < 8) {
        built.pwm_servos[static_cast<std::size_t>(spec.pwm_channel)] = servo.get();
      }
      built.actuators.push_back(std::move(servo));
    } else {
      built.actuators.push_back(make_pd(scene, joint, q0[i]));
    }
    built.physics->set_actuator(static_cast<int>(i), built.actuators.back().get());
  }
  if (!servos) return;
  sim.add<ServoBank>("servo_bank", scene.physics.step, std::move(pairs),
                     scene.robot.supply_voltage_V, scene.robot.supply_resistance_ohm);
  if (scene.robot.controller == RobotConfig::Controller::kStand) {
    built.controller_port = &sim.add<BusMaster>("controller_port", *built.bus);
    built.controller =
        &sim.add<StandingController>("stand_controller", *built.controller_port, std::move(stand));
  } else if (scene.robot.controller == RobotConfig::Controller::kWalk) {
    built.controller_port = &sim.add<BusMaster>("controller_port", *built.bus);
    built.walk_controller =
        &sim.add<WalkingController>("walk_controller", *built.controller_port, built.model,
                                    walking_controller_config(scene.robot.walk));
  }
}

}  // namespace

WalkingControllerConfig walking_controller_config(const WalkConfig& walk) {
  WalkingControllerConfig config;
  config.params.step_period_s = walk.step_period_s;
  config.params.double_support_ratio = walk.double_support_ratio;
  config.params.foot_lift_m = walk.foot_lift_m;
  config.params.torso_height_m = walk.torso_height_m;
  config.params.torso_pitch_rad = walk.torso_pitch_rad;
  config.params.zmp_inward_m = walk.zmp_inward_m;
  config.crouch_s = walk.crouch_s;
  config.servo.compliance_slope = static_cast<std::uint8_t>(walk.compliance_slope);
  config.stabilizer.pitch_rate_gain_s = walk.ankle_pitch_rate_gain_s;
  config.imu.enabled = walk.imu_balance;
  config.imu.pitch_rate_gain_s = walk.imu_rate_gain_s;
  config.imu.roll_rate_gain_s = walk.imu_rate_gain_s;
  config.command_scale = walk.command_scale;
  for (const WalkCommandConfig& c : walk.commands) {
    config.schedule.push_back(
        {c.start, WalkCommand{c.vx_m_s, c.vy_m_s, c.wz_rad_s, c.walk}, c.kick});
  }
  return config;
}

std::vector<double> initial_joint_positions(const Scene& scene, const RobotModel& model,
                                            RandomStream& rng) {
  const auto& movable = model.movable_joints();
  std::vector<double> q(movable.size(), 0.0);
  for (const auto& [name, position_rad] : scene.robot.joint_positions_rad) {
    ErrorContext where;
    where.file = scene.source_path;
    const auto line = scene.robot.joint_position_lines.find(name);
    if (line != scene.robot.joint_position_lines.end()) where.line = line->second;
    const int joint = model.find_joint(name);
    const auto slot = std::find(movable.begin(), movable.end(), joint);
    if (joint < 0 || slot == movable.end()) {
      throw SimError("robot.joints_deg: '" + name + "' is not a movable joint of robot '" +
                         model.name() + "' (" + model.source_path() + ")",
                     where);
    }
    const Joint& spec = model.joints()[joint];
    if (spec.has_limits() && (position_rad < spec.lower_rad || position_rad > spec.upper_rad)) {
      throw SimError("robot.joints_deg." + name + ": " + degrees_text(position_rad) +
                         " deg is outside the joint's limits [" + degrees_text(spec.lower_rad) +
                         ", " + degrees_text(spec.upper_rad) + "] deg",
                     where);
    }
    q[static_cast<std::size_t>(slot - movable.begin())] = position_rad;
  }
  // Placement noise, kept inside the limits. Drawn for every joint, in a fixed order.
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (scene.robot.initial_joint_noise_rad <= 0.0) break;
    const Joint& spec = model.joints()[movable[i]];
    q[i] += rng.normal(0.0, scene.robot.initial_joint_noise_rad);
    if (spec.has_limits()) q[i] = std::clamp(q[i], spec.lower_rad, spec.upper_rad);
  }
  return q;
}

FieldMarkings field_markings(const FieldConfig& field) {
  FieldMarkings markings;
  markings.length_m = field.length_m;
  markings.width_m = field.width_m;
  markings.line_width_m = field.line_width_m;
  markings.centre_circle_diameter_m = field.centre_circle_diameter_m;
  markings.penalty_mark_distance_m = field.penalty_mark_distance_m;
  markings.goal_area_depth_m = field.goal_area_depth_m;
  markings.goal_area_width_m = field.goal_area_width_m;
  markings.border_m = field.border_m;
  markings.carpet_rgb = field.carpet_rgba.head<3>().cast<float>();
  markings.line_rgb = field.line_rgba.head<3>().cast<float>();
  return markings;
}

bool eye_cameras_run(const Scene& scene) {
  return scene.cameras.enabled || scene.record.video.eyes != VideoConfig::Eyes::kNone;
}

bool observer_runs(const Scene& scene) {
  return scene.observer.enabled && scene.record.video.observer;
}

namespace {

/// The card called `name` (the loader checked that it is one), or null.
ProcessorCard* find_card(const BuiltScene& built, const std::string& name) {
  for (ProcessorCard* card : built.processors) {
    if (card->name() == name) return card;
  }
  return nullptr;
}

/// The link that carries `what` from card `from` to card `to`: null when both are the same
/// card (a call), a SimError naming the cards when no scene link joins them.
DataLink* route(const BuiltScene& built, const std::string& from, const std::string& to,
                const std::string& what) {
  if (from == to) return nullptr;
  if (DataLink* link = data_link(built, from, to)) return link;
  ErrorContext where;
  where.file = built.scene.source_path;
  throw SimError(what + " goes from card '" + from + "' to card '" + to +
                     "', but no link of `links` joins them (add one: links: { name: { between: [" +
                     from + ", " + to + "], kind: ethernet_100 } })",
                 where);
}

/// A loop on the eyes needs the cameras, the FPGA and the eye servos; `what` names it.
void require_eye_loop(const BuiltScene& built, const std::string& what) {
  if (built.fpga != nullptr && built.gaze != nullptr) return;
  ErrorContext where;
  where.file = built.scene.source_path;
  throw SimError(what +
                     " needs the eye cameras (cameras.enabled: true), the FPGA (fpga.enabled: "
                     "true) and the eye servos (robot.actuation: servos)",
                 where);
}

}  // namespace

void attach_cameras(BuiltScene& built) {
  if (built.cameras != nullptr) return;
  const Scene& scene = built.scene;
  VisualWorldConfig visuals = scene.visuals;
  visuals.field_enabled = scene.field.enabled;
  visuals.field = field_markings(scene.field);
  visuals.carpet_grain_path = scene.field.grain_texture_path;
  if (visuals.lighting.sun_direction_W.norm() > 0) visuals.lighting.sun_direction_W.normalize();
  int width_px = 0;
  int height_px = 0;
  for (const SensorMount& mount : built.model.sensors()) {
    if (mount.type != SensorMount::Type::kCamera) continue;
    width_px = std::max(width_px, mount.width_px);
    height_px = std::max(height_px, mount.height_px);
  }
  if (scene.observer.enabled) {
    width_px = std::max(width_px, scene.observer.width_px);
    height_px = std::max(height_px, scene.observer.height_px);
  }
  built.renderer = std::make_unique<Renderer>(width_px, height_px);
  built.visuals = std::make_unique<VisualWorld>(*built.renderer, built.model,
                                                built.physics->objects(), visuals);
  built.cameras = &built.sim->add<CameraRig>("cameras", *built.physics, built.model, *built.visuals,
                                             scene.cameras);
  if (eye_cameras_run(scene)) {
    built.cameras->start();
    if (scene.fpga.enabled) {
      built.fpga = &built.sim->add<FpgaVideoPipeline>(
          "fpga", built.cameras->timing(), scene.fpga,
          scene.fpga.vergence.jitter.enabled
              ? std::optional<RandomStream>(RandomStream(scene.seed, "fpga.vergence.jitter"))
              : std::nullopt);
      built.fpga->connect(*built.cameras);
    }
  }
  if (scene.vergence.enabled) {
    require_eye_loop(built, "vergence.enabled: the vergence loop");
    ProcessorCard* card = find_card(built, scene.vergence.card);
    built.vergence = &built.sim->add<VergenceController>(
        "vergence_controller", built.model, built.fpga->port(1), *built.gaze, card, scene.vergence);
  }
  if (scene.tracking.enabled) {
    require_eye_loop(built, "tracking.enabled: ball tracking");
    ProcessorCard* card = find_card(built, scene.tracking.card);
    int class_index = 0;
    for (std::size_t i = 0; i < scene.fpga.blob_classes.size(); ++i) {
      if (scene.fpga.blob_classes[i].name == scene.tracking.blob_class) {
        class_index = static_cast<int>(i);
      }
    }
    // The neck through whichever controller owns the servos' goals (none: eyes only), over
    // the link to the controller's card when the tracker runs on another.
    ServoGoalOwner* neck = built.controller;
    if (neck == nullptr) neck = built.walk_controller;
    if (neck != nullptr) {
      if (DataLink* link = route(built, scene.tracking.card, scene.robot.controller_card,
                                 "tracking: the neck's goals")) {
        built.linked_neck = std::make_unique<LinkedGoalOwner>(*neck, *link);
        neck = built.linked_neck.get();
      }
    }
    built.tracker =
        &built.sim->add<BallTracker>("ball_tracker", built.model, built.fpga->port(0), *built.gaze,
                                     neck, card, class_index, scene.tracking);
  }
  if (scene.football.enabled && built.tracker != nullptr && built.walk_controller != nullptr) {
    BallApproach* football =
        &built.sim->add<BallApproach>("football", built.model, *built.walk_controller,
                                      find_card(built, scene.football.card), scene.football);
    built.football = football;
    // The tracker's sightings, over the link when the two run on different cards.
    DataLink* link =
        route(built, scene.tracking.card, scene.football.card, "football: the ball sightings");
    if (link == nullptr) {
      built.tracker->set_sighting_sink(
          [football](const BallSighting& s) { football->on_sighting(s); });
    } else {
      built.tracker->set_sighting_sink([football, link](const BallSighting& s) {
        link->send(kBallSightingBytes,
                   [football, s](const LinkDelivery&) { football->on_sighting(s); });
      });
    }
  }
  if (scene.observer.enabled) {
    built.observer =
        &built.sim->add<ObserverCamera>("observer", *built.physics, *built.visuals, scene.observer);
    if (observer_runs(scene)) built.observer->start();
  }
}

DataLink* data_link(const BuiltScene& built, const std::string& from, const std::string& to) {
  for (const BuiltScene::CardLink& l : built.links) {
    if (l.from == from && l.to == to) return l.link;
  }
  return nullptr;
}

std::unique_ptr<BuiltScene> build_scene(const Scene& scene) {
  auto built = std::make_unique<BuiltScene>();
  built->scene = scene;
  try {
    built->model = RobotModel::load(scene.robot.model_path);
  } catch (const SimError& error) {
    // Keep the model file's location, and say which scene asked for it.
    std::string referrer = scene.source_path;
    if (scene.robot.model_line > 0) referrer += ":" + std::to_string(scene.robot.model_line);
    throw SimError(error.message() + " (robot.model of " + referrer + ")", error.context());
  }
  const RobotModel& model = built->model;
  built->sim = std::make_unique<Simulator>(scene.seed);
  Simulator& sim = *built->sim;

  RandomStream placement_rng(scene.seed, "robot.placement");
  RobotPlacement placement = scene.robot.placement;
  placement.joint_positions_rad = initial_joint_positions(scene, model, placement_rng);

  built->physics =
      &sim.add<PhysicsWorld>("physics", model, scene.physics, scene.objects, placement);
  attach_actuators(scene, placement.joint_positions_rad, *built);
  built->physics->start();
  if (model.find_sensor("skull_accelerometer") >= 0) {
    built->accelerometer =
        &sim.add<SkullAccelerometer>("skull_accelerometer", *built->physics, model);
    built->accelerometer->start();
    if (built->walk_controller != nullptr) {
      // The walking controller's fall detection reads DOUTX/DOUTY as the FPGA's counters
      // measure them: the last complete period of each.
      const SkullAccelerometer* accelerometer = built->accelerometer;
      built->walk_controller->set_accelerometer_source(
          [accelerometer]() -> std::optional<std::array<DutyCyclePeriod, 2>> {
            const Mxd2020e& sensor = accelerometer->sensor();
            const auto& x = sensor.last_complete_period(Mxd2020eAxis::kX);
            const auto& y = sensor.last_complete_period(Mxd2020eAxis::kY);
            if (!x || !y) return std::nullopt;
            return std::array<DutyCyclePeriod, 2>{*x, *y};
          });
    }
  }
  const int body_imu = model.find_sensor("body_imu");
  if (body_imu >= 0 &&
      model.sensors()[static_cast<std::size_t>(body_imu)].type == SensorMount::Type::kImu) {
    built->body_imu = &sim.add<BodyImuSensor>("body_imu", *built->physics, model);
    built->body_imu->start();
    if (built->walk_controller != nullptr) {
      // The walking controller's balance feedback reads the motion card's ADC conversions.
      const BodyImuSensor* imu = built->body_imu;
      built->walk_controller->set_imu_source(
          [imu]() -> std::optional<BodyImuSample> { return imu->sensor().last_sample(); });
    }
  }
  if (built->walk_controller != nullptr && built->body_imu == nullptr &&
      scene.robot.walk.imu_balance) {
    // The default balance needs the body IMU; without one it would silently not balance, and the
    // stride calibration (measured with it) would not fit.
    ErrorContext where;
    where.file = scene.source_path;
    throw SimError("robot.walk.imu_balance is true, but the robot model " + model.source_path() +
                       " has no body IMU (a <bunny:imu name=\"body_imu\"> element); give "
                       "robot.walk.imu_balance: false and robot.walk.command_scale: [1, 1, 1]",
                   where);
  }
  for (const ProcessorCardConfig& card : scene.processors) {
    built->processors.push_back(&sim.add<ProcessorCard>(card.name, card));
  }
  for (const SceneLinkConfig& l : scene.links) {
    for (int d = 0; d < 2; ++d) {
      const std::string& from = l.cards[static_cast<std::size_t>(d)];
      const std::string& to = l.cards[static_cast<std::size_t>(1 - d)];
      built->links.push_back(
          {from, to, &sim.add<DataLink>(l.link.name + ":" + from + ">" + to, l.link)});
    }
  }
  const bool has_titch44 = std::any_of(built->pwm_servos.begin(), built->pwm_servos.end(),
                                       [](const Titch44Servo* s) { return s != nullptr; });
  if (has_titch44) {
    VorConfig vor = scene.vor;
    if (built->accelerometer == nullptr) vor.enabled = false;  // nothing to stabilise from
    built->gaze = &sim.add<FpgaGazeLoop>("fpga_gaze", built->accelerometer, built->pwm_servos, vor);
    built->gaze->start();
  }
  if (eye_cameras_run(scene) || observer_runs(scene)) attach_cameras(*built);
  return built;
}

}  // namespace bunnysim
