target_sources(${name} PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/datagram_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shared_memory_test.cpp)
