find_package(GTest REQUIRED)
include(GoogleTest)
# One GoogleTest program per folder; every test is registered with ctest.
foreach(suite unit physics cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/*.cpp)
  if(sources)
    add_executable(test_${suite} ${sources})
    if(suite STREQUAL "cli")
      target_link_libraries(test_${suite} PRIVATE cemcd_cli GTest::gtest GTest::gtest_main)
    else()
      target_link_libraries(test_${suite} PRIVATE cemcd_core GTest::gtest GTest::gtest_main)
    endif()
    target_include_directories(test_${suite} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                     ${PROJECT_SOURCE_DIR}/standalone/src)
    target_compile_definitions(test_${suite} PRIVATE CEMCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(suite STREQUAL "cli")
      target_compile_definitions(test_${suite} PRIVATE CEMCD_EXE="$<TARGET_FILE:cemcd>")
      add_dependencies(test_${suite} cemcd)
      # The YADE plugin's state codec needs no YADE header: tested here too.
      target_sources(test_${suite} PRIVATE ${PROJECT_SOURCE_DIR}/yade_plugin/src/bridge.cpp)
      target_include_directories(test_${suite} PRIVATE ${PROJECT_SOURCE_DIR}/yade_plugin/src)
    endif()
    # TIMEOUT catches a hang, it times nothing: the slowest test needs ~190 s of CPU
    # (PaperTrends.CohesionlessSteadyStateFrictionIsPlausible) and, beside two long
    # simulations on a 2-core machine, ran past 600 s of wall time twice.
    gtest_discover_tests(test_${suite} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1500)
  endif()
endforeach()

# The fuzz targets: their corpus and regressions replayed in every build.
add_subdirectory(fuzz)
