target_sources(isc_firmware PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/config_error.cpp
  ${CMAKE_CURRENT_LIST_DIR}/toml_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robot_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/system_config.cpp)
