target_sources(isc_control PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/image_features.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera_servo.cpp)
