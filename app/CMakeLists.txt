# Processes and tools: each is a thin main over lib/ (app/<name>_main.cpp -> pbvs_<name>),
# linked with the lib folders (and the sim library) its includes name, nothing else.
file(GLOB PBVS_APP_MAINS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_main.cpp)
foreach(main ${PBVS_APP_MAINS})
  get_filename_component(stem ${main} NAME_WE)
  string(REGEX REPLACE "_main$" "" name ${stem})
  if(name STREQUAL "bench")
    continue()
  endif()
  add_executable(pbvs_${name} ${main})
  pbvs_link_used_folders(pbvs_${name} ${main})
endforeach()
# The plots' drawing script (lib/metrics/plot.cpp runs it; matplotlib): bin/pbvs_plot.
configure_file(${PROJECT_SOURCE_DIR}/tools/pbvs_plot.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pbvs_plot
               COPYONLY FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
               GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
if(PBVS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  # The stages and their targets are in bench/; bench_main.cpp is the runner.
  file(GLOB PBVS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(pbvs_bench bench_main.cpp ${PBVS_BENCH_SOURCES})
  target_include_directories(pbvs_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(pbvs_bench PRIVATE pbvs benchmark::benchmark)
  if(TARGET pbvs_sim)
    target_link_libraries(pbvs_bench PRIVATE pbvs_sim)
  endif()
endif()
