# Processes and tools: each is a thin main over lib/.
function(pbvs_add_app name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE pbvs ${ARGN})
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/experiment_main.cpp)
  pbvs_add_app(pbvs_experiment experiment_main.cpp)
endif()
if(PBVS_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_main.cpp)
  find_package(benchmark REQUIRED)
  pbvs_add_app(pbvs_bench bench_main.cpp benchmark::benchmark)
endif()
