# sim/scene: the scene file format (docs/scenes.md), its loader and writer; one source a line.
add_library(bunnysim_scene
  divergence_hint.cc
  scene_builder.cc
  scene_loader.cc
  scene_writer.cc
  servo_bank.cc
  yaml_tree.cc)
target_link_libraries(bunnysim_scene
  PUBLIC bunnysim_core bunnysim_model bunnysim_physics bunnysim_actuators bunnysim_bus bunnysim_sensors
         bunnysim_fpga bunnysim_cpu bunnysim_controllers Eigen3::Eigen
  PRIVATE yaml-cpp)
bunnysim_target_defaults(bunnysim_scene)

if(BUNNYSIM_BUILD_TESTS)
  bunnysim_add_test(scene_test
    SOURCES scene_loader_test.cc
    LIBS bunnysim_scene)
endif()
