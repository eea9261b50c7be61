target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/camera_servo_test.cpp)
