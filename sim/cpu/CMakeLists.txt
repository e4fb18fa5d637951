# sim/cpu: the processor cards of the card cage (cost model, task queue) and the links between
# cards and from the FPGA's DMA ports (docs/processors.md).
add_library(bunnysim_cpu
  cost_table.cc
  cost_tables.cc
  link.cc
  processor_card.cc
  processor_kind.cc
  slam_work.cc
  work.cc)
target_link_libraries(bunnysim_cpu PUBLIC bunnysim_core)
bunnysim_target_defaults(bunnysim_cpu)

if(BUNNYSIM_BUILD_TESTS)
  bunnysim_add_test(cpu_test
    SOURCES cost_table_test.cc link_test.cc processor_card_test.cc table1_test.cc
    LIBS bunnysim_cpu)
endif()
