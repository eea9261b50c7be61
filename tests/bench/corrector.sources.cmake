target_sources(isc_bench PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/corrector_bench.cpp
  ${PROJECT_SOURCE_DIR}/tests/control/corrector/corrector_fixture.cpp)
