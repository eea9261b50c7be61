target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/cia402_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cia402_bus_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/candump_socketcan_test.cpp)
