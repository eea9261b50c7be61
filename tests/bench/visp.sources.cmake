# BM_TagDetect640x480 (docs/vision.md): only where tools/visp_tracker was built (ViSP and
# libapriltag found); a no-op otherwise.
if(TARGET isc_visp)
  target_sources(isc_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR}/visp_bench.cpp)
  target_link_libraries(isc_bench PRIVATE isc::visp)
endif()
