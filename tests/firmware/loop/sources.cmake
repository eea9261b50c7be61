target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/closed_loop_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/no_syscall_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mocked_tick_test.cpp)
# The loop on the real drivers (CAN in-process, joint UDP on loopback).
target_sources(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/stop_at_the_drives_test.cpp)
