# sim/sensors: the eye cameras (the rig component, what they see, OV7670 timing, YUYV, noise,
# blur, rolling-shutter bands, the frame struct), the observer camera and the pitch texture.
set(BUNNYSIM_SENSORS_SOURCES
  camera_rig.cc
  observer_camera.cc
  visual_world.cc
  exposure_blur.cc
  ov7670_timing.cc
  rolling_shutter.cc
  mxd2020e.cc
  inertial_mount.cc
  skull_accelerometer.cc
  body_imu.cc
  sensor_noise.cc
  yuyv.cc)
set(BUNNYSIM_SENSORS_TESTS
  camera_frame_test.cc
  exposure_blur_test.cc
  observer_camera_test.cc
  ov7670_timing_test.cc
  rolling_shutter_test.cc
  mxd2020e_test.cc
  skull_accelerometer_test.cc
  body_imu_test.cc
  sensor_noise_test.cc
  yuyv_test.cc)
list(APPEND BUNNYSIM_SENSORS_SOURCES field_texture.cc)
list(APPEND BUNNYSIM_SENSORS_TESTS field_texture_test.cc)

add_library(bunnysim_sensors ${BUNNYSIM_SENSORS_SOURCES})
target_link_libraries(bunnysim_sensors PUBLIC bunnysim_core bunnysim_model bunnysim_physics
                                              bunnysim_render Eigen3::Eigen ${OpenCV_LIBS}
                                       PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(bunnysim_sensors PUBLIC ${OpenCV_INCLUDE_DIRS})
bunnysim_target_defaults(bunnysim_sensors)

if(BUNNYSIM_BUILD_TESTS)
  bunnysim_add_test(sensors_test
    SOURCES ${BUNNYSIM_SENSORS_TESTS}
    LIBS bunnysim_sensors)
endif()
