target_sources(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/datagram_test.cpp)
