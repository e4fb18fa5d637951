# sim/fpga: the skull FPGA's kernels (docs/fpga.md). The video pipeline (camera stream, sync
# extraction, luma sub-sampling, colour blobs) is functional and bit-exact, cycle-agnostic; the
# gaze stabiliser and the PWM generator are added when their files exist.
set(BUNNYSIM_FPGA_SOURCES
  camera_stream.cc
  sync_extractor.cc
  luma_subsampler.cc
  blob_tracker.cc
  vergence_correlator.cc
  burst_timing.cc
  fpga_resources.cc
  dma_port.cc
  video_pipeline.cc
  gaze_loop.cc
  synthetic_cameras.cc)
set(BUNNYSIM_FPGA_TESTS
  camera_stream_test.cc
  sync_extractor_test.cc
  luma_subsampler_test.cc
  blob_tracker_test.cc
  golden_trace_test.cc
  vergence_correlator_test.cc
  burst_timing_test.cc
  video_pipeline_test.cc)

# The gaze stabiliser and the PWM generator (written alongside; built when present). Their
# tests are a separate executable; gaze_titch44_test drives the Titch44 model (actuators).
set(BUNNYSIM_FPGA_SERVO_TESTS)
foreach(unit gaze_stabiliser pwm_generator)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${unit}.cc")
    list(APPEND BUNNYSIM_FPGA_SOURCES ${unit}.cc)
  endif()
endforeach()
foreach(test gaze_stabiliser_test pwm_generator_test gaze_titch44_test)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${test}.cc")
    list(APPEND BUNNYSIM_FPGA_SERVO_TESTS ${test}.cc)
  endif()
endforeach()

add_library(bunnysim_fpga ${BUNNYSIM_FPGA_SOURCES})
target_link_libraries(bunnysim_fpga PUBLIC bunnysim_core bunnysim_sensors bunnysim_actuators Eigen3::Eigen
  nlohmann_json::nlohmann_json)
bunnysim_target_defaults(bunnysim_fpga)

if(BUNNYSIM_BUILD_TESTS)
  bunnysim_add_test(fpga_test
    SOURCES ${BUNNYSIM_FPGA_TESTS}
    LIBS bunnysim_fpga ${OpenCV_LIBS})
  if(BUNNYSIM_FPGA_SERVO_TESTS)
    bunnysim_add_test(fpga_servo_test
      SOURCES ${BUNNYSIM_FPGA_SERVO_TESTS}
      LIBS bunnysim_fpga bunnysim_actuators)
  endif()
endif()
