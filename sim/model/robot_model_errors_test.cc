// Malformed URDF files: each must fail with a SimError naming the file, the line of the offending
// element and what was wrong (DESIGN.md §8). The files sit in tests/data/urdf/bad_*.urdf, each
// saying on its first line what it breaks, so the CLI tests (`bunnysim check FILE`) can reuse them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "sim/core/error.h"
#include "sim/model/robot_model.h"

namespace bunnysim {
namespace {

const std::string kDataDir = std::string(BUNNYSIM_SOURCE_DIR) + "/tests/data/urdf";

struct BadFile {
  const char* file;    ///< under tests/data/urdf
  int line;            ///< expected line in the message (0: not checked)
  const char* phrase;  ///< part of the message saying what was wrong
};

void PrintTo(const BadFile& bad, std::ostream* os) {
  *os << bad.file;
}

class BadUrdfTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadUrdfTest, FailsWithFileLineAndReason) {
  const BadFile& bad = GetParam();
  const std::string path = kDataDir + "/" + bad.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    (void)RobotModel::load(path);
    FAIL() << bad.file << " loaded without error";
  } catch (const SimError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.context().file, path);
    EXPECT_NE(what.find(path + ":" + std::to_string(bad.line) + ": "), std::string::npos)
        << "expected line " << bad.line << " in: " << what;
    EXPECT_EQ(e.context().line, bad.line) << what;
    EXPECT_NE(what.find(bad.phrase), std::string::npos)
        << "expected \"" << bad.phrase << "\" in: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadUrdfTest,
    ::testing::Values(
        // tinyxml2 reports an unclosed element at the line where it opens.
        BadFile{"bad_xml_syntax.urdf", 4,
                "XML syntax error: element not closed by a matching end tag (<link>)"},
        BadFile{"bad_not_robot.urdf", 2, "(expected <robot>)"},
        BadFile{"bad_unknown_extension.urdf", 16,
                "unknown element <bunny:foo> (expected one of bunny:actuator"},
        BadFile{"bad_negative_mass.urdf", 12, "link 'arm': mass -1 kg is not positive"},
        BadFile{"bad_inertia_not_pd.urdf", 13, "link 'arm': inertia is not positive definite"},
        BadFile{"bad_inertia_triangle.urdf", 13,
                "link 'arm': inertia violates the triangle inequality"},
        BadFile{"bad_unknown_parent_link.urdf", 5,
                "joint 'shoulder': parent link 'nowhere' not found"},
        BadFile{"bad_joint_limits.urdf", 8, "joint 'shoulder': lower limit 1 > upper limit -1"},
        BadFile{"bad_zero_axis.urdf", 7, "joint 'shoulder': axis is zero"},
        BadFile{"bad_joint_type.urdf", 4, "type 'floating' is not supported"},
        BadFile{"bad_origin_xyz.urdf", 4, "Malformed parent origin element for joint [shoulder]"},
        BadFile{"bad_massless_movable.urdf", 10,
                "link 'arm' has no mass but hangs on movable joint 'shoulder'"},
        BadFile{"bad_duplicate_bus_id.urdf", 29,
                "duplicate Dynamixel id 1 (already used on line 28"},
        BadFile{"bad_duplicate_pwm.urdf", 29, "duplicate pwm_channel 3 (already used on line 28"},
        BadFile{"bad_actuator_unknown_joint.urdf", 16, "joint 'wrist' not found"},
        BadFile{"bad_actuator_fixed_joint.urdf", 28, "joint 'mount' is fixed"},
        BadFile{"bad_actuator_type.urdf", 16,
                "unknown actuator type 'mx28' (expected ax12a, titch44 or default)"},
        BadFile{"bad_ax12_id_range.urdf", 16, "Dynamixel id 254 out of range (expected 0..253"},
        BadFile{"bad_ax12_missing_id.urdf", 16, "missing attribute 'id'"},
        BadFile{"bad_direction.urdf", 16, "direction 2 is not +1 or -1"},
        BadFile{"bad_number_attribute.urdf", 16, "id=\"one\" is not an integer"},
        BadFile{"bad_unknown_attribute.urdf", 16, "unknown attribute 'zero_ofset_deg'"},
        BadFile{"bad_sensor_unknown_link.urdf", 16, "link 'torso' not found"},
        BadFile{"bad_xyz_attribute.urdf", 16, "xyz=\"1 2\" is not 3 numbers"},
        BadFile{"bad_camera_fov.urdf", 16, "hfov_deg 180 out of range (expected 0 < hfov < 180)"},
        BadFile{"bad_camera_size.urdf", 16, "image size 0x480 is not positive"},
        BadFile{"bad_mesh_missing.urdf", 16, "/tests/data/urdf/meshes/missing.stl' not found"},
        BadFile{"bad_mesh_garbage.urdf", 16, "meshes/garbage.stl': cannot read mesh: "}));

TEST(BadUrdfTest, MissingFileIsNamed) {
  const std::string path = kDataDir + "/no_such_robot.urdf";
  try {
    (void)RobotModel::load(path);
    FAIL() << "loaded a missing file";
  } catch (const SimError& e) {
    EXPECT_EQ(e.context().file, path);
    EXPECT_NE(std::string(e.what()).find(path + ": URDF file not found"), std::string::npos)
        << e.what();
  }
}

TEST(BadUrdfTest, DirectoryIsNotAUrdfFile) {
  EXPECT_THROW((void)RobotModel::load(kDataDir), SimError);
}

// A file far larger than any robot description is refused before it is read (a sparse file: it
// takes no disk space).
TEST(BadUrdfTest, AHugeFileIsRefusedBeforeItIsRead) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "bunnysim_huge_robot.urdf";
  { std::ofstream(path).put('<'); }
  std::filesystem::resize_file(path, std::uintmax_t{100} << 20);
  try {
    (void)RobotModel::load(path.string());
    ADD_FAILURE() << "loaded a 100 MiB file";
  } catch (const SimError& e) {
    EXPECT_EQ(e.context().file, path.string());
    EXPECT_NE(std::string(e.what()).find("the URDF file is 100 MiB (expected at most 64 MiB"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

// Problems only urdfdom sees: its messages are passed on, with the line of the element they name.
TEST(BadUrdfTest, UrdfdomMessagesCarryTheNamedElementsLine) {
  const std::string urdf = R"(<robot name="r">
  <link name="a"/>
  <link name="b">
    <visual><geometry><box size="1 2"/></geometry></visual>
  </link>
</robot>)";
  try {
    (void)RobotModel::parse(urdf, "inline.urdf", "/tmp");
    FAIL() << "accepted a box with two sizes";
  } catch (const SimError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.context().line, 3) << what;
    EXPECT_NE(what.find("inline.urdf:3: invalid URDF: "), std::string::npos) << what;
    EXPECT_NE(what.find("Could not parse visual element for Link [b]"), std::string::npos) << what;
  }
}

TEST(BadUrdfTest, TwoRootsAreRejected) {
  const std::string urdf = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
</robot>)";
  try {
    (void)RobotModel::parse(urdf, "inline.urdf", "/tmp");
    FAIL() << "accepted two unconnected links";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.urdf:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("root"), std::string::npos) << e.what();
  }
}

TEST(BadUrdfTest, ExtensionInsideALinkIsRejected) {
  const std::string urdf = R"(<robot name="r">
  <link name="a">
    <bunny:imu name="imu" link="a"/>
  </link>
</robot>)";
  try {
    (void)RobotModel::parse(urdf, "inline.urdf", "/tmp");
    FAIL() << "accepted a nested extension element";
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.urdf:3: <bunny:imu> inside <link>"),
              std::string::npos)
        << e.what();
  }
}

// --- Values a fuzzer found to crash or hang the simulator ------------------------------------

/// The SimError of parsing `urdf` (relative meshes from tests/data/urdf); fails the test when it
/// loads.
SimError refusal(const std::string& urdf) {
  try {
    (void)RobotModel::parse(urdf, "inline.urdf", kDataDir);
  } catch (const SimError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded:\n" << urdf;
  return SimError("none");
}

void expect_refused(const std::string& urdf, int line, const std::string& phrase) {
  const SimError e = refusal(urdf);
  EXPECT_EQ(e.context().file, "inline.urdf");
  EXPECT_EQ(e.context().line, line) << e.what();
  EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos)
      << "expected \"" << phrase << "\" in: " << e.what();
}

/// A base with an arm on a revolute joint; `ARM` is replaced by the arm link's contents, `JOINT`
/// by more of the joint (its origin, say) and `MORE` by more elements of the robot.
std::string arm_robot(const std::string& arm, const std::string& joint = "",
                      const std::string& more = "") {
  std::string urdf = R"(<robot name="r">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>JOINT
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">ARM</link>MORE
</robot>)";
  urdf.replace(urdf.find("ARM"), 3, arm);
  urdf.replace(urdf.find("JOINT"), 5, joint);
  urdf.replace(urdf.find("MORE"), 4, more);
  return urdf;
}

const std::string kArmMass = R"(<inertial><mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>)";

// A joint closing a loop (foot back to hip) made build_tree walk the loop until memory ran out;
// a link with two parent joints was accepted (urdfdom keeps the last). Both are refused at the
// second joint, naming the first.
TEST(BadUrdfTest, LoopsAndSecondParentsAreRefused) {
  const std::string chain = R"(<robot name="r">
  <link name="base"/>
  <joint name="hip" type="fixed"><parent link="base"/><child link="thigh"/></joint>
  <link name="thigh"/>
  <joint name="knee" type="fixed"><parent link="thigh"/><child link="foot"/></joint>
  <link name="foot"/>
  <joint name="loop" type="fixed"><parent link="foot"/><child link="thigh"/></joint>
</robot>)";
  expect_refused(chain, 7,
                 "joint 'loop': link 'thigh' already has parent joint 'hip' (line 3); the links "
                 "must form a tree");
  const std::string two_parents = R"(<robot name="r">
  <link name="base"/>
  <joint name="a" type="fixed"><parent link="base"/><child link="left"/></joint>
  <link name="left"/>
  <joint name="b" type="fixed"><parent link="base"/><child link="right"/></joint>
  <link name="right"/>
  <joint name="c" type="fixed"><parent link="left"/><child link="tip"/></joint>
  <joint name="d" type="fixed"><parent link="right"/><child link="tip"/></joint>
  <link name="tip"/>
</robot>)";
  expect_refused(two_parents, 8, "joint 'd': link 'tip' already has parent joint 'c' (line 7)");
  // A loop through the root leaves no root: urdfdom itself reports that.
  const std::string root_loop = R"(<robot name="r">
  <link name="base"/>
  <joint name="a" type="fixed"><parent link="base"/><child link="arm"/></joint>
  <link name="arm"/>
  <joint name="b" type="fixed"><parent link="arm"/><child link="base"/></joint>
</robot>)";
  expect_refused(root_loop, 1, "No root link found");
}

// Values that overflowed inside one ODE step and aborted the process (ODE INTERNAL ERROR in
// dxNormalize4), or gave it infinite speeds: refused with their line and the range (docs/model.md,
// "Limits").
TEST(BadUrdfTest, AbsurdLengthsMassesAndEffortsAreRefused) {
  expect_refused(arm_robot(kArmMass, "\n    <origin xyz=\"1e300 0 0\"/>"), 5,
                 "joint 'shoulder': origin xyz=\"1e+300 0 0\" is more than 1000 m from the "
                 "parent link's frame (expected each coordinate within ±1000 m)");
  expect_refused(arm_robot(kArmMass + R"(<collision><origin xyz="0 0 -2000"/>
      <geometry><sphere radius="0.1"/></geometry></collision>)"),
                 9, "link 'arm' <collision>: origin xyz=\"0 0 -2000\" is more than 1000 m");
  expect_refused(
      arm_robot(kArmMass +
                R"(<collision><geometry><box size="1e-300 1 1"/></geometry></collision>)"),
      9, "link 'arm' <collision>: box size x 1e-300 m is out of range (expected 1e-06 to 1000 m)");
  expect_refused(
      arm_robot(kArmMass + R"(<visual><geometry><sphere radius="1e300"/></geometry></visual>)"), 9,
      "sphere radius 1e+300 m is out of range");
  expect_refused(arm_robot(kArmMass + R"(<collision><geometry>
      <mesh filename="meshes/unit_cube.stl" scale="1e300 1e300 1e300"/></geometry></collision>)"),
                 10,
                 "mesh scale 1e+300 1e+300 1e+300 is out of range (expected factors of magnitude "
                 "1e-06 to 1e+06)");
  expect_refused(arm_robot(kArmMass + R"(<collision><geometry>
      <mesh filename="meshes/unit_cube.stl" scale="1e4 1 1"/></geometry></collision>)"),
                 10, "unit_cube.stl' spans 10000 m");
  expect_refused(arm_robot(R"(<inertial><mass value="1e300"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>)"),
                 8, "link 'arm': mass 1e+300 kg is out of range (expected 1e-06 to 10000 kg");
  expect_refused(arm_robot(R"(<inertial><mass value="1"/>
      <inertia ixx="1e300" ixy="0" ixz="0" iyy="1e300" iyz="0" izz="1e300"/></inertial>)"),
                 9, "link 'arm': inertia is out of range (principal moments 1e+300");
  expect_refused(arm_robot(R"(<inertial><mass value="1"/>
      <inertia ixx="1e-300" ixy="0" ixz="0" iyy="1e-300" iyz="0" izz="1e-300"/></inertial>)"),
                 9, "expected 1e-15 to 1e+06 kg·m²");
  std::string effort = arm_robot(kArmMass);
  effort.replace(effort.find("effort=\"1\""), 10, "effort=\"1e300\"");
  expect_refused(effort, 6,
                 "joint 'shoulder': effort limit 1e+300 is out of range (expected 0 to 10000");
  // At the limits the model loads.
  EXPECT_NO_THROW((void)RobotModel::parse(
      arm_robot(
          kArmMass + R"(<collision><geometry><box size="1e-6 1000 1"/></geometry></collision>)",
          "\n    <origin xyz=\"1000 -1000 0\"/>"),
      "inline.urdf", kDataDir));
}

/// `arm_robot` with a camera of `size` ("640x480") and `fps` on the arm.
std::string camera_robot(int width, int height, const std::string& fps) {
  return arm_robot(kArmMass, "",
                   "\n  <bunny:camera name=\"eye\" link=\"arm\" width=\"" + std::to_string(width) +
                       "\" height=\"" + std::to_string(height) + "\" hfov_deg=\"60\" fps=\"" + fps +
                       "\"/>");
}

// `check` said OK to cameras that `run` then could not build: a frame too large to allocate
// (bad_alloc in the renderer), an odd width or a rate the OV7670 timing refuses, a rate whose
// frame clock overflows (std::invalid_argument). The model loader refuses them all.
TEST(BadUrdfTest, CamerasTheRigCannotTimeOrRenderAreRefused) {
  expect_refused(camera_robot(100000, 100000, "30"), 10,
                 "<bunny:camera name=\"eye\">: image size 100000x100000 is too large (expected "
                 "width, height at most 2048)");
  expect_refused(camera_robot(2147483647, 2, "30"), 10, "image size 2147483647x2 is too large");
  expect_refused(camera_robot(641, 480, "30"), 10,
                 "image size 641x480: the width is odd (expected an even width");
  expect_refused(camera_robot(640, 480, "60"), 10,
                 "fps 60 is out of range for image size 640x480 (expected 0.01 to 30.0117: the "
                 "OV7670 timing needs 33.3203 ms to read out one frame");
  expect_refused(camera_robot(640, 480, "1e9"), 10, "fps 1e+09 is out of range");
  expect_refused(camera_robot(640, 480, "1e-9"), 10, "fps 1e-09 is out of range");
  expect_refused(camera_robot(2048, 2048, "3"), 10,
                 "fps 3 is out of range for image size 2048x2048 (expected 0.01 to 2.6344");
  for (const auto& [width, height, fps] :
       {std::tuple{640, 480, "30.0117"}, std::tuple{2, 1, "30"}, std::tuple{2048, 2048, "2.6344"},
        std::tuple{640, 480, "0.01"}}) {
    EXPECT_NO_THROW(
        (void)RobotModel::parse(camera_robot(width, height, fps), "inline.urdf", kDataDir))
        << width << "x" << height << " at " << fps << " fps";
  }
}

TEST(BadUrdfTest, EmptyTextIsRejected) {
  EXPECT_THROW((void)RobotModel::parse("", "empty.urdf", "/tmp"), SimError);
  EXPECT_THROW((void)RobotModel::parse("<robot name=\"r\"/>", "nolinks.urdf", "/tmp"), SimError);
}

}  // namespace
}  // namespace bunnysim
