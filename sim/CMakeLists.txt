# The simulator library: one target per folder, dependencies pointing one way (DESIGN.md §2):
# core <- model <- physics <- {actuators, bus, sensors}; record; scene (assembles) <- app.
foreach(dir core model physics actuators bus sensors fpga cpu record scene app)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
