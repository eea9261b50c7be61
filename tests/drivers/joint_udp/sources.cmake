target_sources(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/joint_udp_test.cpp)
