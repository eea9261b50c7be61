target_sources(${name} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/virtuose_link_test.cpp)
