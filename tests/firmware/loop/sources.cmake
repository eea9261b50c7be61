target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/closed_loop_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/no_syscall_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mocked_tick_test.cpp)
