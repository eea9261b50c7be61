target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/robot_config_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/system_config_test.cpp)
