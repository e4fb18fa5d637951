// Loading a RobotModel: the URDF is read twice, by tinyxml2 (syntax errors with their line, the
// line of every element, the project's <bunny:*> extension elements) and by urdfdom (the URDF
// itself). Everything urdfdom accepts is then validated for simulation: physical inertias, mass
// only where it can be simulated, limits, axes, meshes that load, and the extensions' wiring.
#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <regex>
#include <set>
#include <sstream>
#include <system_error>
#include <tuple>
#include <unordered_map>

#include "sim/core/error.h"
#include "sim/core/time.h"
#include "sim/model/robot_model.h"

namespace bunnysim {

namespace {

using tinyxml2::XMLElement;

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Relative tolerance of the inertia checks (values printed with a few digits still pass).
constexpr double kInertiaTolerance = 1e-3;
// Dynamixel protocol 1.0: IDs 0..253 address one servo, 254 (0xFE) is the broadcast ID.
constexpr int kMaxDynamixelId = 253;
const Eigen::Vector4d kDefaultRgba(0.7, 0.7, 0.7, 1.0);

// Lengths of a model (docs/model.md, "Limits"): every origin within 1 km of its frame, every
// shape and mesh between 1 µm and 1 km. Beyond them ODE's arithmetic overflows or degenerates
// within a step (a joint origin at 1e300 m aborts the process in ODE's dxNormalize4).
constexpr double kMaxOffsetM = 1000.0;
constexpr double kMinShapeM = 1e-6;
constexpr double kMaxShapeM = 1000.0;
// Masses (kg), principal moments of inertia (kg·m²) and joint efforts (N·m or N) likewise: a link
// of 1e300 kg or 1e300 kg·m² aborts ODE in its first step, one of 1e-300 gives it infinite speeds.
constexpr double kMinMassKg = 1e-6;
constexpr double kMaxMassKg = 1e4;
constexpr double kMinInertiaKgM2 = 1e-15;
constexpr double kMaxInertiaKgM2 = 1e6;
constexpr double kMaxEffort = 1e4;

// Cameras (docs/model.md, "Limits"): what the renderer and the OV7670 frame timing of the camera
// rig take (sim/sensors/camera_rig.cc, camera_timing_config(); ov7670_timing.h). A width is
// whole YUYV pixel pairs; 2048 x 2048 keeps a stereo rig's frames within about 400 MB.
constexpr int kMaxCameraSidePx = 2048;
constexpr double kMinCameraFps = 0.01;
// The OV7670 timing: a 24 MHz pixel clock, 2 PCLK a pixel, lines of the image width plus 144
// pixels of blanking (at least 784) and frames of the image height plus 30 lines (at least 510).
constexpr double kCameraPclkHz = 24.0e6;
constexpr int kCameraPclkPerPixel = 2;
constexpr int kCameraBlankingPixels = 144;
constexpr int kCameraMinLinePixels = 784;
constexpr int kCameraBlankingLines = 30;
constexpr int kCameraMinFrameLines = 510;

// ---------------------------------------------------------------------------------------------
// Numbers in attribute values: strict, locale-independent, the whole text must be consumed.

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) {
    s.remove_prefix(1);
  }
  while (!s.empty() && is_space(s.back())) {
    s.remove_suffix(1);
  }
  return s;
}

bool parse_double(std::string_view text, double* out) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value)) return false;
  *out = value;
  return true;
}

bool parse_int(std::string_view text, int* out) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  int value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size()) return false;
  *out = value;
  return true;
}

// Whitespace-separated numbers; false when any is not a finite number.
bool parse_doubles(std::string_view text, std::vector<double>* out) {
  out->clear();
  std::string_view s = trim(text);
  while (!s.empty()) {
    std::size_t n = 0;
    while (n < s.size() && s[n] != ' ' && s[n] != '\t' && s[n] != '\n' && s[n] != '\r') {
      ++n;
    }
    double value = 0.0;
    if (!parse_double(s.substr(0, n), &value)) return false;
    out->push_back(value);
    s = trim(s.substr(n));
  }
  return true;
}

std::string format_number(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

// URDF's roll-pitch-yaw: R = Rz(yaw) · Ry(pitch) · Rx(roll).
Eigen::Matrix3d rpy_to_rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The frame of one camera's image (its lines and blanking) in ticks, as the camera rig times it:
// a frame period shorter than this cannot be kept.
Tick camera_frame_lines_ticks(int width_px, int height_px) {
  const Tick pclk_ticks = std::llround(static_cast<double>(kTicksPerSecond) / kCameraPclkHz);
  const Tick line_pixels = std::max(kCameraMinLinePixels, width_px + kCameraBlankingPixels);
  const Tick frame_lines = std::max(kCameraMinFrameLines, height_px + kCameraBlankingLines);
  return frame_lines * line_pixels * kCameraPclkPerPixel * pclk_ticks;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (q.norm() > 0.0) q.normalize();
  X.linear() = q.toRotationMatrix();
  return X;
}

// Child elements called `name`, in document order.
std::vector<const XMLElement*> children(const XMLElement* parent, const char* name) {
  std::vector<const XMLElement*> out;
  if (parent == nullptr) return out;
  for (const XMLElement* e = parent->FirstChildElement(name); e != nullptr;
       e = e->NextSiblingElement(name)) {
    out.push_back(e);
  }
  return out;
}

int line_of(const XMLElement* e, int fallback) {
  return e != nullptr ? e->GetLineNum() : fallback;
}

// A human phrase for a tinyxml2 syntax error.
std::string describe_xml_error(const tinyxml2::XMLDocument& doc) {
  std::string what;
  switch (doc.ErrorID()) {
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      return "the file is empty (expected a <robot> element)";
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      what = "element not closed by a matching end tag";
      break;
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      what = "malformed attribute (expected name=\"value\")";
      break;
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      what = "malformed element";
      break;
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      what = "malformed comment";
      break;
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      what = "malformed text";
      break;
    default:
      what = doc.ErrorName();
      break;
  }
  // tinyxml2's own text ends with the element concerned ("...: XMLElement name=link").
  const std::string detail = doc.ErrorStr() != nullptr ? doc.ErrorStr() : "";
  const std::size_t colon = detail.find(": ");
  if (colon != std::string::npos) {
    std::string element = detail.substr(colon + 2);
    constexpr std::string_view kElement = "XMLElement name=";
    if (element.starts_with(kElement)) element = "<" + element.substr(kElement.size()) + ">";
    what += " (" + element + ")";
  }
  return "XML syntax error: " + what;
}

// ---------------------------------------------------------------------------------------------
// urdfdom reports problems only through console_bridge: collect them while it parses, print none.

// The handler console_bridge calls while urdfdom parses. It lives as long as the process:
// console_bridge keeps a pointer to the last handler replaced (restorePreviousOutputHandler swaps
// the two), so a handler destroyed after one parse could be called later. Outside a parse it
// drops everything.
class UrdfdomLogSink : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (errors_ == nullptr || level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    std::string message = text;
    constexpr std::string_view kPrefix = "urdfdom: ";
    if (message.starts_with(kPrefix)) message.erase(0, kPrefix.size());
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
      message.pop_back();
    }
    errors_->push_back(message);
  }
  /// Where error messages go until the next call (nullptr: nowhere).
  void collect_into(std::vector<std::string>* errors) { errors_ = errors; }

 private:
  std::vector<std::string>* errors_ = nullptr;
};

// console_bridge's handler is process-wide: one urdfdom parse at a time, under this mutex.
std::mutex& urdfdom_mutex() {
  static std::mutex mutex;
  return mutex;
}

// Installs the sink for one parse (with the caller holding urdfdom_mutex()), collecting urdfdom's
// errors into `errors`; puts the caller's handler and log level back afterwards.
class UrdfdomLogCapture {
 public:
  explicit UrdfdomLogCapture(std::vector<std::string>* errors)
      : previous_level_(console_bridge::getLogLevel()) {
    sink().collect_into(errors);
    console_bridge::useOutputHandler(&sink());
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  }
  ~UrdfdomLogCapture() {
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(previous_level_);
    sink().collect_into(nullptr);
  }
  UrdfdomLogCapture(const UrdfdomLogCapture&) = delete;
  UrdfdomLogCapture& operator=(const UrdfdomLogCapture&) = delete;

 private:
  static UrdfdomLogSink& sink() {
    static UrdfdomLogSink* const instance = new UrdfdomLogSink;  // never destroyed, see above
    return *instance;
  }
  console_bridge::LogLevel previous_level_;
};

// The mesh file a URDF filename refers to: file:// stripped, relative to the URDF's folder.
std::string resolve_mesh_path(const std::string& filename, const std::string& base_dir) {
  std::string path = filename;
  constexpr std::string_view kFileScheme = "file://";
  if (path.starts_with(kFileScheme)) path.erase(0, kFileScheme.size());
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  return p.lexically_normal().string();
}

}  // namespace

// ---------------------------------------------------------------------------------------------

/// Builds one RobotModel from URDF text; holds the DOM and urdfdom model while it works.
class RobotModelBuilder {
 public:
  RobotModelBuilder(const std::string& text, std::string source_name, std::string base_dir)
      : text_(text), source_(std::move(source_name)), base_dir_(std::move(base_dir)) {}

  RobotModel build() {
    parse_xml();
    index_dom();
    check_joint_links();
    parse_urdfdom();
    model_.name_ = urdf_->getName();
    model_.source_path_ = source_;
    build_links();
    build_joints();
    build_tree();
    validate_masses();
    parse_extensions();
    finish_actuators();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& message, int line) const {
    ErrorContext context;
    context.file = source_;
    context.line = line;
    throw SimError(message, context);
  }

  // An <origin> as urdfdom read it: finite, and within kMaxOffsetM of the frame it is given in
  // (`frame` names it: "the parent link's frame").
  void check_origin(const urdf::Pose& pose, const std::string& what, const std::string& frame,
                    int line) const {
    const Eigen::Vector3d p(pose.position.x, pose.position.y, pose.position.z);
    const Eigen::Vector4d q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    if (!p.allFinite() || !q.allFinite() || !(q.norm() > 0.0)) {
      fail(what + "origin is not finite (expected finite xyz and rpy)", line);
    }
    if (p.cwiseAbs().maxCoeff() > kMaxOffsetM) {
      fail(what + "origin xyz=\"" + format_number(p.x()) + " " + format_number(p.y()) + " " +
               format_number(p.z()) + "\" is more than " + format_number(kMaxOffsetM) + " m from " +
               frame + " (expected each coordinate within ±" + format_number(kMaxOffsetM) + " m)",
           line);
    }
  }

  // --- XML syntax and the element index --------------------------------------------------------

  void parse_xml() {
    if (doc_.Parse(text_.data(), text_.size()) != tinyxml2::XML_SUCCESS) {
      fail(describe_xml_error(doc_), doc_.ErrorLineNum());
    }
    robot_ = doc_.RootElement();
    if (robot_ == nullptr) fail("no XML element found (expected a <robot> element)", 0);
    if (std::string_view(robot_->Name()) != "robot") {
      fail("root element is <" + std::string(robot_->Name()) + "> (expected <robot>)",
           robot_->GetLineNum());
    }
  }

  void index_dom() {
    for (const XMLElement* e : children(robot_, "link")) {
      if (const char* name = e->Attribute("name")) link_xml_.emplace(name, e);
    }
    for (const XMLElement* e : children(robot_, "joint")) {
      if (const char* name = e->Attribute("name")) joint_xml_.emplace(name, e);
    }
    for (const XMLElement* e : children(robot_, "material")) {
      if (const char* name = e->Attribute("name")) material_xml_.emplace(name, e);
    }
  }

  // A joint naming a link that does not exist: say so plainly, at the line of the reference.
  void check_joint_links() const {
    for (const XMLElement* joint : children(robot_, "joint")) {
      const char* joint_name = joint->Attribute("name");
      for (const char* role : {"parent", "child"}) {
        const XMLElement* ref = joint->FirstChildElement(role);
        const char* link = ref != nullptr ? ref->Attribute("link") : nullptr;
        if (link == nullptr || link_xml_.count(link) != 0) continue;
        fail("joint '" + std::string(joint_name != nullptr ? joint_name : "") + "': " + role +
                 " link '" + link + "' not found (expected the name of a <link> element)",
             ref->GetLineNum());
      }
    }
  }

  // --- urdfdom -----------------------------------------------------------------------------------

  void parse_urdfdom() {
    std::vector<std::string> errors;
    {
      const std::lock_guard<std::mutex> lock(urdfdom_mutex());
      const UrdfdomLogCapture capture(&errors);
      try {
        urdf_ = urdf::parseURDF(text_);
      } catch (const std::exception& e) {
        // urdfdom throws for some problems (a malformed version attribute, say).
        urdf_.reset();
        errors.emplace_back(e.what());
      }
    }
    // urdfdom logs some problems (a number it cannot read, say) and still returns a model.
    if (urdf_ && errors.empty()) return;
    if (errors.empty()) errors.emplace_back("urdfdom rejected the file without saying why");
    std::string message = "invalid URDF: ";
    for (std::size_t i = 0; i < errors.size(); ++i) {
      message += (i > 0 ? "; " : "") + errors[i];
    }
    fail(message, line_of_named_element(errors));
  }

  // The line of the first link, joint or material that urdfdom's messages name ("joint [j]",
  // "link 'a'"); the <robot> line when none is named.
  int line_of_named_element(const std::vector<std::string>& messages) const {
    static const std::regex kNamed(R"((joint|link|material)\s+(?:link\s+)?[\['"]([^\]'"]*)[\]'"])",
                                   std::regex::icase);
    for (const std::string& m : messages) {
      for (auto it = std::sregex_iterator(m.begin(), m.end(), kNamed); it != std::sregex_iterator();
           ++it) {
        std::string kind = (*it)[1].str();
        std::transform(kind.begin(), kind.end(), kind.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        const std::string name = (*it)[2].str();
        const auto& table = kind == "joint"  ? joint_xml_
                            : kind == "link" ? link_xml_
                                             : material_xml_;
        if (const auto found = table.find(name); found != table.end()) {
          return found->second->GetLineNum();
        }
      }
    }
    return robot_->GetLineNum();
  }

  // --- links ------------------------------------------------------------------------------------

  void build_links() {
    for (const XMLElement* xml : children(robot_, "link")) {
      const char* name = xml->Attribute("name");
      urdf::LinkConstSharedPtr src = urdf_->getLink(name != nullptr ? name : "");
      if (!src) fail("link without a usable name (expected name=\"...\")", xml->GetLineNum());
      Link link;
      link.name = src->name;
      link.source_line = xml->GetLineNum();
      build_inertial(*src, xml, &link);
      build_visuals(*src, xml, &link);
      build_collisions(*src, xml, &link);
      model_.links_.push_back(std::move(link));
    }
  }

  void build_inertial(const urdf::Link& src, const XMLElement* xml, Link* link) {
    if (!src.inertial) return;
    const urdf::Inertial& in = *src.inertial;
    const XMLElement* inertial_xml = xml->FirstChildElement("inertial");
    const int inertial_line = line_of(inertial_xml, link->source_line);
    const int mass_line =
        line_of(inertial_xml ? inertial_xml->FirstChildElement("mass") : nullptr, inertial_line);
    const int inertia_line =
        line_of(inertial_xml ? inertial_xml->FirstChildElement("inertia") : nullptr, inertial_line);
    const std::string what = "link '" + link->name + "': ";

    if (!std::isfinite(in.mass) || in.mass < 0.0) {
      fail(what + "mass " + format_number(in.mass) +
               " kg is not positive (expected <mass value> > 0)",
           mass_line);
    }
    if (in.mass > 0.0 && (in.mass < kMinMassKg || in.mass > kMaxMassKg)) {
      fail(what + "mass " + format_number(in.mass) + " kg is out of range (expected " +
               format_number(kMinMassKg) + " to " + format_number(kMaxMassKg) +
               " kg, or 0 for a massless link)",
           mass_line);
    }
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) fail(what + "inertia has a non-finite entry", inertia_line);
    if (in.mass == 0.0) {
      // Mass 0 with zero inertia is URDF's other way of writing a massless link.
      if (!I.isZero(0.0)) {
        fail(what +
                 "mass 0 kg is not positive but the inertia is not zero (expected <mass value> "
                 "> 0, or no <inertial> for a massless link)",
             mass_line);
      }
      return;
    }

    // Inertia about the COM in link axes: I_L = R · I · Rᵀ, R the inertial origin's rotation.
    check_origin(
        in.origin, what + "<inertial> ", "the link's frame",
        line_of(inertial_xml ? inertial_xml->FirstChildElement("origin") : nullptr, inertial_line));
    const Eigen::Isometry3d X_LI = to_isometry(in.origin);
    link->inertial.mass_kg = in.mass;
    link->inertial.p_LCm = X_LI.translation();
    link->inertial.I_Cm_L = X_LI.linear() * I * X_LI.linear().transpose();
    check_inertia(I, what, inertia_line);
  }

  // Physically valid: positive definite, and each principal moment at most the sum of the others.
  void check_inertia(const Eigen::Matrix3d& I, const std::string& what, int line) const {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(I, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d& m = solver.eigenvalues();  // ascending
    const std::string moments =
        format_number(m[0]) + ", " + format_number(m[1]) + ", " + format_number(m[2]) + " kg·m²";
    if (!(m[0] > 0.0) || m[0] <= 1e-12 * m[2]) {
      fail(what + "inertia is not positive definite (principal moments " + moments +
               "; expected all > 0)",
           line);
    }
    if (m[0] < kMinInertiaKgM2 || m[2] > kMaxInertiaKgM2) {
      fail(what + "inertia is out of range (principal moments " + moments + "; expected " +
               format_number(kMinInertiaKgM2) + " to " + format_number(kMaxInertiaKgM2) + " kg·m²)",
           line);
    }
    if (m[0] + m[1] < m[2] * (1.0 - kInertiaTolerance)) {
      fail(what + "inertia violates the triangle inequality (principal moments " + moments +
               "; expected each at most the sum of the other two)",
           line);
    }
  }

  // The shape element (<box>, <cylinder>, <sphere>, <mesh>) of a <visual> or <collision>.
  static const XMLElement* shape_xml(const XMLElement* element) {
    const XMLElement* geometry = element ? element->FirstChildElement("geometry") : nullptr;
    return geometry ? geometry->FirstChildElement() : nullptr;
  }

  Geometry build_geometry(const urdf::GeometrySharedPtr& src, const std::string& what, int line) {
    if (!src) fail(what + "has no geometry (expected <geometry> with a shape)", line);
    Geometry g;
    const auto positive = [&](double value, const char* name) {
      if (!(std::isfinite(value) && value > 0.0)) {
        fail(what + name + " " + format_number(value) + " m is not positive (expected > 0)", line);
      }
      if (value < kMinShapeM || value > kMaxShapeM) {
        fail(what + name + " " + format_number(value) + " m is out of range (expected " +
                 format_number(kMinShapeM) + " to " + format_number(kMaxShapeM) + " m)",
             line);
      }
      return value;
    };
    switch (src->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*src);
        g.kind = Geometry::Kind::kBox;
        // One statement each, so that x is reported before y and z.
        const double x = positive(box.dim.x, "box size x");
        const double y = positive(box.dim.y, "box size y");
        const double z = positive(box.dim.z, "box size z");
        g.box_size_m = Eigen::Vector3d(x, y, z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*src);
        g.kind = Geometry::Kind::kCylinder;
        g.radius_m = positive(cylinder.radius, "cylinder radius");
        g.length_m = positive(cylinder.length, "cylinder length");
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*src);
        g.kind = Geometry::Kind::kSphere;
        g.radius_m = positive(sphere.radius, "sphere radius");
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*src);
        g.kind = Geometry::Kind::kMesh;
        g.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        if (!g.mesh_scale.allFinite() || (g.mesh_scale.array() == 0.0).any()) {
          fail(what + "mesh scale has a zero or non-finite factor (expected non-zero numbers)",
               line);
        }
        // The vertices are floats: a scale beyond float's range would make them infinite.
        if ((g.mesh_scale.array().abs() > 1e6).any() || (g.mesh_scale.array().abs() < 1e-6).any()) {
          fail(what + "mesh scale " + format_number(g.mesh_scale.x()) + " " +
                   format_number(g.mesh_scale.y()) + " " + format_number(g.mesh_scale.z()) +
                   " is out of range (expected factors of magnitude 1e-06 to 1e+06)",
               line);
        }
        if (mesh.filename.starts_with("package://")) {
          fail(what + "mesh '" + mesh.filename +
                   "': package:// URIs are not supported (expected a path relative to the URDF's "
                   "folder, or absolute)",
               line);
        }
        g.mesh_path = resolve_mesh_path(mesh.filename, base_dir_);
        g.mesh_index = load_mesh(g.mesh_path, g.mesh_scale, what, line);
        break;
      }
    }
    return g;
  }

  // Each mesh file is read once per model; each (file, scale) is stored once.
  int load_mesh(const std::string& path, const Eigen::Vector3d& scale, const std::string& what,
                int line) {
    const auto key = std::make_tuple(path, scale.x(), scale.y(), scale.z());
    if (const auto found = mesh_index_.find(key); found != mesh_index_.end()) return found->second;
    auto cached = raw_meshes_.find(path);
    if (cached == raw_meshes_.end()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) {
        fail(what + "mesh file '" + path + "' not found (expected an existing mesh file)", line);
      }
      try {
        cached = raw_meshes_.emplace(path, load_triangle_mesh(path)).first;
      } catch (const SimError& e) {
        fail(what + "mesh '" + path + "': " + e.message(), line);
      }
    }
    TriangleMesh mesh = scale == Eigen::Vector3d::Ones()
                            ? cached->second
                            : scale_triangle_mesh(cached->second, scale);
    // As for shapes: a mesh larger than kMaxShapeM (after its scale) is refused.
    const Eigen::AlignedBox3d bounds = mesh.bounds_m();
    const double extent_m = bounds.isEmpty() ? 0.0 : bounds.sizes().maxCoeff();
    const double reach_m = bounds.isEmpty() ? 0.0
                                            : std::max(bounds.min().cwiseAbs().maxCoeff(),
                                                       bounds.max().cwiseAbs().maxCoeff());
    if (!std::isfinite(reach_m) || extent_m > kMaxShapeM || reach_m > kMaxOffsetM) {
      fail(what + "mesh '" + path + "' spans " + format_number(extent_m) + " m, " +
               format_number(reach_m) + " m from its origin, with its scale (expected at most " +
               format_number(kMaxShapeM) + " m, within " + format_number(kMaxOffsetM) + " m)",
           line);
    }
    model_.meshes_.push_back(std::move(mesh));
    const int index = static_cast<int>(model_.meshes_.size()) - 1;
    mesh_index_.emplace(key, index);
    return index;
  }

  void build_visuals(const urdf::Link& src, const XMLElement* xml, Link* link) {
    const std::vector<const XMLElement*> dom = children(xml, "visual");
    for (std::size_t i = 0; i < src.visual_array.size(); ++i) {
      const urdf::Visual& v = *src.visual_array[i];
      const XMLElement* v_xml = i < dom.size() ? dom[i] : nullptr;
      VisualElement out;
      out.source_line = line_of(v_xml, link->source_line);
      const std::string what = "link '" + link->name + "' <visual>: ";
      out.geometry = build_geometry(v.geometry, what, line_of(shape_xml(v_xml), out.source_line));
      check_origin(v.origin, what, "the link's frame",
                   line_of(v_xml ? v_xml->FirstChildElement("origin") : nullptr, out.source_line));
      out.X_LG = to_isometry(v.origin);
      out.material_name = v.material_name;
      out.rgba = visual_rgba(v_xml, what);
      link->visuals.push_back(std::move(out));
    }
  }

  // Colour of a visual: its own <material><color>, else the named top-level material's.
  Eigen::Vector4d visual_rgba(const XMLElement* visual, const std::string& what) const {
    const XMLElement* material = visual ? visual->FirstChildElement("material") : nullptr;
    if (material == nullptr) return kDefaultRgba;
    if (const XMLElement* color = material->FirstChildElement("color")) {
      return parse_rgba(color, what);
    }
    if (const char* name = material->Attribute("name")) {
      if (const auto found = material_xml_.find(name); found != material_xml_.end()) {
        if (const XMLElement* color = found->second->FirstChildElement("color")) {
          return parse_rgba(color, "material '" + std::string(name) + "': ");
        }
      }
    }
    return kDefaultRgba;
  }

  Eigen::Vector4d parse_rgba(const XMLElement* color, const std::string& what) const {
    const char* text = color->Attribute("rgba");
    std::vector<double> v;
    if (text == nullptr || !parse_doubles(text, &v) || v.size() != 4 ||
        std::any_of(v.begin(), v.end(), [](double c) { return c < 0.0 || c > 1.0; })) {
      fail(what + "<color rgba=\"" + std::string(text ? text : "") +
               "\"> is not a colour (expected 4 numbers in 0..1)",
           color->GetLineNum());
    }
    return Eigen::Vector4d(v[0], v[1], v[2], v[3]);
  }

  void build_collisions(const urdf::Link& src, const XMLElement* xml, Link* link) {
    const std::vector<const XMLElement*> dom = children(xml, "collision");
    for (std::size_t i = 0; i < src.collision_array.size(); ++i) {
      const urdf::Collision& c = *src.collision_array[i];
      const XMLElement* c_xml = i < dom.size() ? dom[i] : nullptr;
      CollisionElement out;
      out.source_line = line_of(c_xml, link->source_line);
      const std::string what = "link '" + link->name + "' <collision>: ";
      out.geometry = build_geometry(c.geometry, what, line_of(shape_xml(c_xml), out.source_line));
      check_origin(c.origin, what, "the link's frame",
                   line_of(c_xml ? c_xml->FirstChildElement("origin") : nullptr, out.source_line));
      out.X_LG = to_isometry(c.origin);
      link->collisions.push_back(std::move(out));
    }
  }

  // --- joints -----------------------------------------------------------------------------------

  void build_joints() {
    for (const XMLElement* xml : children(robot_, "joint")) {
      const char* name = xml->Attribute("name");
      urdf::JointConstSharedPtr src = urdf_->getJoint(name != nullptr ? name : "");
      if (!src) fail("joint without a usable name (expected name=\"...\")", xml->GetLineNum());
      model_.joints_.push_back(build_joint(*src, xml));
    }
  }

  Joint build_joint(const urdf::Joint& src, const XMLElement* xml) const {
    Joint joint;
    joint.name = src.name;
    joint.source_line = xml->GetLineNum();
    const std::string what = "joint '" + joint.name + "': ";
    switch (src.type) {
      case urdf::Joint::REVOLUTE:
        joint.type = Joint::Type::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = Joint::Type::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = Joint::Type::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        joint.type = Joint::Type::kFixed;
        break;
      default:
        fail(what + "type '" + std::string(xml->Attribute("type") ? xml->Attribute("type") : "") +
                 "' is not supported (expected revolute, continuous, prismatic or fixed)",
             joint.source_line);
    }
    joint.parent_link = model_.find_link(src.parent_link_name);
    joint.child_link = model_.find_link(src.child_link_name);
    check_origin(src.parent_to_joint_origin_transform, what, "the parent link's frame",
                 line_of(xml->FirstChildElement("origin"), joint.source_line));
    joint.X_PJ = to_isometry(src.parent_to_joint_origin_transform);

    // Axis: unit length; a movable joint needs a direction.
    const Eigen::Vector3d axis(src.axis.x, src.axis.y, src.axis.z);
    const double norm = axis.norm();
    if (joint.movable()) {
      if (!std::isfinite(norm) || norm < 1e-9) {
        fail(what + "axis is zero (expected <axis xyz=\"x y z\"> with a non-zero direction)",
             line_of(xml->FirstChildElement("axis"), joint.source_line));
      }
      joint.axis_J = axis / norm;
    } else if (std::isfinite(norm) && norm >= 1e-9) {
      joint.axis_J = axis / norm;
    }

    // Limits: position range for revolute/prismatic, effort and velocity for every movable joint.
    const int limit_line = line_of(xml->FirstChildElement("limit"), joint.source_line);
    if (src.limits) {
      const urdf::JointLimits& lim = *src.limits;
      if (joint.has_limits()) {
        if (!(std::isfinite(lim.lower) && std::isfinite(lim.upper))) {
          fail(what + "position limits are not finite", limit_line);
        }
        if (lim.lower > lim.upper) {
          fail(what + "lower limit " + format_number(lim.lower) + " > upper limit " +
                   format_number(lim.upper) + " (expected lower <= upper)",
               limit_line);
        }
        joint.lower_rad = lim.lower;
        joint.upper_rad = lim.upper;
      }
      if (!(std::isfinite(lim.effort) && lim.effort >= 0.0)) {
        fail(what + "effort limit " + format_number(lim.effort) + " is negative (expected >= 0)",
             limit_line);
      }
      if (!(std::isfinite(lim.velocity) && lim.velocity >= 0.0)) {
        fail(
            what + "velocity limit " + format_number(lim.velocity) + " is negative (expected >= 0)",
            limit_line);
      }
      if (lim.effort > kMaxEffort) {
        fail(what + "effort limit " + format_number(lim.effort) +
                 " is out of range (expected 0 to " + format_number(kMaxEffort) + ", N·m or N)",
             limit_line);
      }
      joint.effort_limit = lim.effort;
      joint.velocity_limit = lim.velocity;
    }
    if (joint.type == Joint::Type::kContinuous) {
      joint.lower_rad = -std::numeric_limits<double>::infinity();
      joint.upper_rad = std::numeric_limits<double>::infinity();
    }

    if (src.dynamics) {
      const int dyn_line = line_of(xml->FirstChildElement("dynamics"), joint.source_line);
      if (!(std::isfinite(src.dynamics->damping) && src.dynamics->damping >= 0.0)) {
        fail(what + "damping " + format_number(src.dynamics->damping) +
                 " is negative (expected >= 0)",
             dyn_line);
      }
      if (!(std::isfinite(src.dynamics->friction) && src.dynamics->friction >= 0.0)) {
        fail(what + "friction " + format_number(src.dynamics->friction) +
                 " is negative (expected >= 0)",
             dyn_line);
      }
      joint.damping = src.dynamics->damping;
      joint.friction = src.dynamics->friction;
    }
    return joint;
  }

  // --- tree -------------------------------------------------------------------------------------

  void build_tree() {
    auto& links = model_.links_;
    auto& joints = model_.joints_;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Joint& joint = joints[j];
      if (joint.parent_link < 0 || joint.child_link < 0) {
        fail("joint '" + joint.name + "': parent or child link not found", joint.source_line);
      }
      // urdfdom keeps the last parent of a link given two (a joint closing a loop is one), and
      // the walk below would then go round the loop for ever: a link has one parent joint.
      Link& child = links[static_cast<std::size_t>(joint.child_link)];
      if (child.parent_joint >= 0) {
        const Joint& first = joints[static_cast<std::size_t>(child.parent_joint)];
        fail("joint '" + joint.name + "': link '" + child.name + "' already has parent joint '" +
                 first.name + "' (line " + std::to_string(first.source_line) +
                 "); the links must form a tree, so each link is the child of one joint (a loop "
                 "of joints cannot be simulated)",
             joint.source_line);
      }
      links[static_cast<std::size_t>(joint.parent_link)].child_joints.push_back(
          static_cast<int>(j));
      child.parent_joint = static_cast<int>(j);
    }
    model_.root_link_ = model_.find_link(urdf_->getRoot() ? urdf_->getRoot()->name : "");
    if (model_.root_link_ < 0) fail("no root link found (expected a tree of links)", 0);

    // Movable joints in document order, and every joint parent before child for link_poses().
    model_.movable_index_.assign(joints.size(), -1);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (!joints[j].movable()) continue;
      model_.movable_index_[j] = static_cast<int>(model_.movable_joints_.size());
      model_.movable_joints_.push_back(static_cast<int>(j));
    }
    std::vector<int> pending = {model_.root_link_};
    while (!pending.empty()) {
      const int link = pending.back();
      pending.pop_back();
      for (const int j : links[static_cast<std::size_t>(link)].child_joints) {
        model_.joint_order_.push_back(j);
        pending.push_back(joints[static_cast<std::size_t>(j)].child_link);
      }
    }
    if (model_.joint_order_.size() != joints.size()) {
      fail("the links do not form one tree (expected every link reachable from the root '" +
               links[static_cast<std::size_t>(model_.root_link_)].name + "')",
           robot_->GetLineNum());
    }
  }

  // Mass of a link plus every link fixed to it below (the rigid body physics makes of them).
  double fixed_group_mass_kg(int link) const {
    const Link& l = model_.links_[static_cast<std::size_t>(link)];
    double mass_kg = l.inertial.mass_kg;
    for (const int j : l.child_joints) {
      const Joint& joint = model_.joints_[static_cast<std::size_t>(j)];
      if (!joint.movable()) mass_kg += fixed_group_mass_kg(joint.child_link);
    }
    return mass_kg;
  }

  // A link without mass can be simulated only as part of a body with mass: fixed to its parent,
  // or carrying massive links fixed to it. A movable joint with no mass below it cannot be.
  void validate_masses() const {
    for (std::size_t i = 0; i < model_.links_.size(); ++i) {
      const Link& link = model_.links_[i];
      if (link.inertial.mass_kg > 0.0 || link.parent_joint < 0) continue;
      const Joint& parent = model_.joints_[static_cast<std::size_t>(link.parent_joint)];
      if (!parent.movable() || fixed_group_mass_kg(static_cast<int>(i)) > 0.0) continue;
      fail("link '" + link.name + "' has no mass but hangs on movable joint '" + parent.name +
               "' (expected an <inertial> with mass > 0 on it or on a link fixed to it, or a "
               "fixed joint)",
           link.source_line);
    }
  }

  // --- extensions -------------------------------------------------------------------------------

  // Attributes of an extension element: every one known, the required ones present.
  void check_attributes(const XMLElement* e, const std::vector<std::string_view>& allowed) const {
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      if (std::find(allowed.begin(), allowed.end(), a->Name()) != allowed.end()) continue;
      std::string list;
      for (const std::string_view name : allowed) {
        list += (list.empty() ? "" : ", ") + std::string(name);
      }
      fail("<" + std::string(e->Name()) + ">: unknown attribute '" + a->Name() +
               "' (expected one of " + list + ")",
           e->GetLineNum());
    }
  }

  std::string required(const XMLElement* e, const char* name) const {
    const char* value = e->Attribute(name);
    if (value == nullptr) {
      fail("<" + std::string(e->Name()) + ">: missing attribute '" + name + "'", e->GetLineNum());
    }
    return value;
  }

  int int_attribute(const XMLElement* e, const char* name, int fallback) const {
    const char* text = e->Attribute(name);
    if (text == nullptr) return fallback;
    int value = 0;
    if (!parse_int(text, &value)) {
      fail("<" + std::string(e->Name()) + ">: attribute " + name + "=\"" + text +
               "\" is not an integer (expected an integer)",
           e->GetLineNum());
    }
    return value;
  }

  double double_attribute(const XMLElement* e, const char* name, double fallback) const {
    const char* text = e->Attribute(name);
    if (text == nullptr) return fallback;
    double value = 0.0;
    if (!parse_double(text, &value)) {
      fail("<" + std::string(e->Name()) + ">: attribute " + name + "=\"" + text +
               "\" is not a number (expected a finite number)",
           e->GetLineNum());
    }
    return value;
  }

  Eigen::Vector3d vector3_attribute(const XMLElement* e, const char* name) const {
    const char* text = e->Attribute(name);
    if (text == nullptr) return Eigen::Vector3d::Zero();
    std::vector<double> v;
    if (!parse_doubles(text, &v) || v.size() != 3) {
      fail("<" + std::string(e->Name()) + ">: attribute " + name + "=\"" + text +
               "\" is not 3 numbers (expected \"x y z\")",
           e->GetLineNum());
    }
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }

  Eigen::Isometry3d pose_attributes(const XMLElement* e) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = vector3_attribute(e, "xyz");
    X.linear() = rpy_to_rotation(vector3_attribute(e, "rpy"));
    return X;
  }

  // A <bunny:*> element anywhere but directly under <robot> would be silently ignored: refuse it.
  void check_nested_extensions(const XMLElement* e) const {
    for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
      if (std::string_view(c->Name()).starts_with("bunny:")) {
        fail("<" + std::string(c->Name()) + "> inside <" + e->Name() +
                 "> (expected extension elements as direct children of <robot>)",
             c->GetLineNum());
      }
      check_nested_extensions(c);
    }
  }

  void parse_extensions() {
    for (const XMLElement* e = robot_->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (!name.starts_with("bunny:")) {
        check_nested_extensions(e);
      } else if (name == "bunny:actuator") {
        parse_actuator(e);
      } else if (name == "bunny:camera") {
        parse_sensor(e, SensorMount::Type::kCamera);
      } else if (name == "bunny:accelerometer") {
        parse_sensor(e, SensorMount::Type::kAccelerometer);
      } else if (name == "bunny:imu") {
        parse_sensor(e, SensorMount::Type::kImu);
      } else {
        fail("unknown element <" + std::string(name) +
                 "> (expected one of bunny:actuator, bunny:camera, bunny:accelerometer, "
                 "bunny:imu)",
             e->GetLineNum());
      }
    }
  }

  void parse_actuator(const XMLElement* e) {
    const int line = e->GetLineNum();
    check_attributes(e, {"joint", "type", "id", "pwm_channel", "direction", "zero_offset_deg"});
    const std::string joint_name = required(e, "joint");
    const std::string what = "<bunny:actuator joint=\"" + joint_name + "\">: ";
    const int j = model_.find_joint(joint_name);
    if (j < 0) {
      fail(what + "joint '" + joint_name + "' not found (expected the name of a movable <joint>)",
           line);
    }
    Joint& joint = model_.joints_[static_cast<std::size_t>(j)];
    if (!joint.movable()) {
      fail(what + "joint '" + joint_name + "' is fixed (expected a movable joint)", line);
    }
    if (const auto first = actuator_line_.find(j); first != actuator_line_.end()) {
      fail(what + "joint '" + joint_name + "' already has an actuator (line " +
               std::to_string(first->second) + "; expected one per joint)",
           line);
    }

    ActuatorSpec spec;
    const std::string type = required(e, "type");
    if (type == "ax12a") {
      spec.type = ActuatorSpec::Type::kAx12a;
    } else if (type == "titch44") {
      spec.type = ActuatorSpec::Type::kTitch44;
    } else if (type == "default") {
      spec.type = ActuatorSpec::Type::kDefault;
    } else {
      fail(what + "unknown actuator type '" + type + "' (expected ax12a, titch44 or default)",
           line);
    }

    // Bus wiring: an AX-12+ has a Dynamixel ID, a micro servo an FPGA PWM channel.
    const bool has_id = e->Attribute("id") != nullptr;
    const bool has_pwm = e->Attribute("pwm_channel") != nullptr;
    if (spec.type == ActuatorSpec::Type::kAx12a) {
      if (!has_id) fail(what + "missing attribute 'id' (expected the Dynamixel ID, 0..253)", line);
      if (has_pwm) fail(what + "attribute 'pwm_channel' applies only to type titch44", line);
      spec.bus_id = int_attribute(e, "id", -1);
      if (spec.bus_id < 0 || spec.bus_id > kMaxDynamixelId) {
        fail(what + "Dynamixel id " + std::to_string(spec.bus_id) +
                 " out of range (expected 0..253; 254 is the broadcast ID)",
             line);
      }
      if (const auto first = bus_id_line_.find(spec.bus_id); first != bus_id_line_.end()) {
        fail(what + "duplicate Dynamixel id " + std::to_string(spec.bus_id) +
                 " (already used on line " + std::to_string(first->second) +
                 "; expected unique bus ids)",
             line);
      }
      bus_id_line_.emplace(spec.bus_id, line);
    } else if (spec.type == ActuatorSpec::Type::kTitch44) {
      if (has_id) fail(what + "attribute 'id' applies only to type ax12a", line);
      if (!has_pwm) {
        fail(what + "missing attribute 'pwm_channel' (expected an FPGA PWM channel >= 0)", line);
      }
      spec.pwm_channel = int_attribute(e, "pwm_channel", -1);
      if (spec.pwm_channel < 0) {
        fail(what + "pwm_channel " + std::to_string(spec.pwm_channel) +
                 " is negative (expected >= 0)",
             line);
      }
      if (const auto first = pwm_line_.find(spec.pwm_channel); first != pwm_line_.end()) {
        fail(what + "duplicate pwm_channel " + std::to_string(spec.pwm_channel) +
                 " (already used on line " + std::to_string(first->second) +
                 "; expected unique PWM channels)",
             line);
      }
      pwm_line_.emplace(spec.pwm_channel, line);
    } else if (has_id || has_pwm) {
      fail(what + "type default takes neither 'id' nor 'pwm_channel'", line);
    }

    spec.direction = int_attribute(e, "direction", 1);
    if (spec.direction != 1 && spec.direction != -1) {
      fail(what + "direction " + std::to_string(spec.direction) + " is not +1 or -1", line);
    }
    spec.zero_offset_rad = double_attribute(e, "zero_offset_deg", 0.0) * kDegToRad;
    joint.actuator = spec;
    actuator_line_.emplace(j, line);
  }

  void parse_sensor(const XMLElement* e, SensorMount::Type type) {
    const int line = e->GetLineNum();
    if (type == SensorMount::Type::kCamera) {
      check_attributes(e, {"name", "link", "xyz", "rpy", "width", "height", "hfov_deg", "fps"});
    } else {
      check_attributes(e, {"name", "link", "xyz", "rpy"});
    }
    SensorMount sensor;
    sensor.type = type;
    sensor.name = required(e, "name");
    const std::string what = "<" + std::string(e->Name()) + " name=\"" + sensor.name + "\">: ";
    if (model_.find_sensor(sensor.name) >= 0) {
      fail(what + "sensor name '" + sensor.name + "' is already used (expected unique names)",
           line);
    }
    const std::string link = required(e, "link");
    sensor.link = model_.find_link(link);
    if (sensor.link < 0) {
      fail(what + "link '" + link + "' not found (expected the name of a <link>)", line);
    }
    sensor.X_LS = pose_attributes(e);
    if (sensor.X_LS.translation().cwiseAbs().maxCoeff() > kMaxOffsetM) {
      fail(what + "xyz is more than " + format_number(kMaxOffsetM) +
               " m from the link's frame (expected each coordinate within ±" +
               format_number(kMaxOffsetM) + " m)",
           line);
    }

    if (type == SensorMount::Type::kCamera) {
      required(e, "width");
      required(e, "height");
      required(e, "hfov_deg");
      required(e, "fps");
      sensor.width_px = int_attribute(e, "width", 0);
      sensor.height_px = int_attribute(e, "height", 0);
      const std::string size =
          "image size " + std::to_string(sensor.width_px) + "x" + std::to_string(sensor.height_px);
      if (sensor.width_px <= 0 || sensor.height_px <= 0) {
        fail(what + size + " is not positive (expected width, height > 0)", line);
      }
      if (sensor.width_px > kMaxCameraSidePx || sensor.height_px > kMaxCameraSidePx) {
        fail(what + size + " is too large (expected width, height at most " +
                 std::to_string(kMaxCameraSidePx) + ")",
             line);
      }
      if (sensor.width_px % 2 != 0) {
        fail(what + size +
                 ": the width is odd (expected an even width: the camera sends YUYV "
                 "pixel pairs)",
             line);
      }
      const double hfov_deg = double_attribute(e, "hfov_deg", 0.0);
      if (!(hfov_deg > 0.0 && hfov_deg < 180.0)) {
        fail(what + "hfov_deg " + format_number(hfov_deg) +
                 " out of range (expected 0 < hfov < 180)",
             line);
      }
      sensor.horizontal_fov_rad = hfov_deg * kDegToRad;
      sensor.frame_rate_hz = double_attribute(e, "fps", 0.0);
      if (!(sensor.frame_rate_hz > 0.0)) {
        fail(
            what + "fps " + format_number(sensor.frame_rate_hz) + " is not positive (expected > 0)",
            line);
      }
      // The frame clock's period (rounded to the picosecond as ClockDomain rounds it) must hold
      // the sensor's whole frame of lines.
      const Tick lines_ticks = camera_frame_lines_ticks(sensor.width_px, sensor.height_px);
      const double max_fps =
          static_cast<double>(kTicksPerSecond) / static_cast<double>(lines_ticks);
      if (sensor.frame_rate_hz < kMinCameraFps ||
          std::llround(static_cast<double>(kTicksPerSecond) / sensor.frame_rate_hz) < lines_ticks) {
        char range[96];
        std::snprintf(range, sizeof range, "%g to %.4f", kMinCameraFps,
                      std::floor(max_fps * 1e4) / 1e4);
        fail(what + "fps " + format_number(sensor.frame_rate_hz) + " is out of range for " + size +
                 " (expected " + range + ": the OV7670 timing needs " +
                 format_number(lines_ticks * 1e-9) +
                 " ms to read out one frame of that size at its 24 MHz pixel clock)",
             line);
      }
    }
    model_.sensors_.push_back(std::move(sensor));
  }

  // A joint the file gives no <bunny:actuator> gets the default actuator.
  void finish_actuators() {
    for (Joint& joint : model_.joints_) {
      if (joint.movable() && !joint.actuator) joint.actuator = ActuatorSpec{};
    }
  }

  const std::string& text_;
  std::string source_;
  std::string base_dir_;
  tinyxml2::XMLDocument doc_;
  const XMLElement* robot_ = nullptr;
  std::unordered_map<std::string, const XMLElement*> link_xml_;
  std::unordered_map<std::string, const XMLElement*> joint_xml_;
  std::unordered_map<std::string, const XMLElement*> material_xml_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::map<std::string, TriangleMesh> raw_meshes_;
  std::map<std::tuple<std::string, double, double, double>, int> mesh_index_;
  std::map<int, int> actuator_line_;  ///< joint index -> line of its <bunny:actuator>
  std::map<int, int> bus_id_line_;    ///< Dynamixel id -> line
  std::map<int, int> pwm_line_;       ///< PWM channel -> line
  RobotModel model_;
};

// ---------------------------------------------------------------------------------------------

RobotModel RobotModel::parse(const std::string& urdf_text, const std::string& source_name,
                             const std::string& base_dir) {
  return RobotModelBuilder(urdf_text, source_name, base_dir).build();
}

RobotModel RobotModel::load(const std::string& urdf_path) {
  ErrorContext context;
  context.file = urdf_path;
  std::error_code ec;
  const std::filesystem::path path(urdf_path);
  if (!std::filesystem::exists(path, ec)) {
    throw SimError("URDF file not found (expected an existing file)", context);
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw SimError("cannot read the URDF file: not a regular file", context);
  }
  // Far above any robot description (models/bunny.urdf is under 100 kB; meshes are separate
  // files): a larger file is not a URDF, and reading it whole would only exhaust memory.
  constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t{64} << 20;
  if (const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
      !ec && bytes > kMaxUrdfBytes) {
    throw SimError("the URDF file is " + std::to_string(bytes >> 20) +
                       " MiB (expected at most 64 MiB: a robot description, its meshes in "
                       "separate files)",
                   context);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SimError(std::string("cannot open the URDF file: ") + std::strerror(errno), context);
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SimError("cannot read the URDF file (read error)", context);
  const std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  return parse(text.str(), urdf_path, dir.string());
}

}  // namespace bunnysim
