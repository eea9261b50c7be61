# isc::drivers — implementations of the hal/ interfaces for real devices (UDP,
# SocketCAN/CiA 402, POSIX shared memory). Wire formats (packed, versioned structs) stay
# inside this folder. The simulated devices and the device ends of each protocol are
# isc::sim (drivers/sim/), a sibling backend the production firmware can leave out.

# The vision writer is its own small library so a ViSP program links only it (C API).
add_library(isc_vision_writer STATIC vision_shm/isc_vision_writer.cpp vision_shm/vision_shm_record.cpp
                                     vision_shm/writer_segment.cpp)
add_library(isc::vision_writer ALIAS isc_vision_writer)
target_include_directories(isc_vision_writer PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_vision_writer PRIVATE isc_warnings rt m)
target_compile_features(isc_vision_writer PUBLIC cxx_std_20)
set_target_properties(isc_vision_writer PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME vision_writer)

# The scene truth a simulated cell publishes for the ViSP tracker's `sim:` source: its own
# small C library, like the vision writer (docs/protocols.md, "Scene truth shared memory").
add_library(isc_scene_truth STATIC vision_shm/isc_scene_truth.cpp vision_shm/scene_truth_record.cpp)
add_library(isc::scene_truth ALIAS isc_scene_truth)
target_include_directories(isc_scene_truth PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_scene_truth PUBLIC isc::vision_writer PRIVATE isc_warnings rt m)
target_compile_features(isc_scene_truth PUBLIC cxx_std_20)
set_target_properties(isc_scene_truth PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME scene_truth)

add_library(isc_drivers STATIC
  clock/monotonic_clock.cpp
  common/datagram.cpp
  common/datagram_link.cpp
  common/mapping_guard.cpp
  common/shared_memory.cpp
  common/udp_socket.cpp
  virtuose/virtuose_wire.cpp
  virtuose/virtuose_udp_device.cpp
  joint_udp/joint_udp_wire.cpp
  joint_udp/joint_udp_drives.cpp
  can/cia402.cpp
  can/cia402_bus.cpp
  can/socketcan_transport.cpp
  can/cannelloni_wire.cpp
  can/udp_can_transport.cpp
  can/candump_recorder.cpp
  vision_shm/vision_shm_reader.cpp
  vision_shm/scene_truth_reader.cpp)
add_library(isc::drivers ALIAS isc_drivers)

# Seam for Haption's closed VirtuoseAPI (not redistributable, not installed here).
option(ISC_WITH_VIRTUOSE_API "Build the Haption VirtuoseAPI haptic backend (needs virtuoseAPI.h and its library)" OFF)
if(ISC_WITH_VIRTUOSE_API)
  find_path(VIRTUOSE_API_INCLUDE_DIR NAMES virtuoseAPI.h VirtuoseAPI.h PATHS ENV VIRTUOSE_API_DIR PATH_SUFFIXES include)
  find_library(VIRTUOSE_API_LIBRARY NAMES virtuose virtuoseDLL virtuoseAPI PATHS ENV VIRTUOSE_API_DIR PATH_SUFFIXES lib)
  if(VIRTUOSE_API_INCLUDE_DIR AND VIRTUOSE_API_LIBRARY)
    message(STATUS "isc: VirtuoseAPI found in ${VIRTUOSE_API_INCLUDE_DIR}: building VirtuoseApiDevice")
    target_sources(isc_drivers PRIVATE virtuose/virtuose_api_device.cpp)
    target_include_directories(isc_drivers SYSTEM PRIVATE ${VIRTUOSE_API_INCLUDE_DIR})
    # With the coupling at the device the backend renders eq. (17) with PSPM itself
    # (DeviceCoupling, docs/haptics.md): the one driver that needs the control library.
    target_link_libraries(isc_drivers PRIVATE ${VIRTUOSE_API_LIBRARY} isc::control)
    target_compile_definitions(isc_drivers PUBLIC ISC_HAVE_VIRTUOSE_API=1)
    set(ISC_HAVE_VIRTUOSE_API ON PARENT_SCOPE)  # the config parser (isc_firmware) accepts the backend
  else()
    message(WARNING "isc: ISC_WITH_VIRTUOSE_API=ON but virtuoseAPI.h or its library was not found "
                    "(set VIRTUOSE_API_DIR to the Haption SDK); skipping the VirtuoseAPI backend. "
                    "The UDP Virtuose link (drivers/virtuose/virtuose_udp_device) is still built.")
  endif()
endif()

target_include_directories(isc_drivers PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/isc>)
target_link_libraries(isc_drivers PUBLIC isc::hal isc::vision_writer isc::scene_truth PRIVATE PkgConfig::SODIUM isc_warnings rt)
target_compile_features(isc_drivers PUBLIC cxx_std_20)
set_target_properties(isc_drivers PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME drivers)
install(TARGETS isc_drivers isc_vision_writer isc_scene_truth EXPORT iscTargets)

add_subdirectory(sim)
