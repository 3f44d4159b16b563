# One static library per folder (pbvs_<folder>_lib), each linking only the folders below it; the
# layers of docs/DESIGN.md "Layout" are these DEPS. The configure step also reads every source
# of a folder and stops, naming the file and the include, if it includes a folder of ours that
# is not in its DEPS: a new upward include fails the build instead of creeping in.

set(PBVS_LIB_FOLDERS "" CACHE INTERNAL "")

# Stops configuring, naming the file and the line, if one of `sources` includes a header
# "<prefix><name>/..." (or "<prefix><file>.h", counted as ".") whose <name> is not in
# `allowed`; `what` says whose rule it is.
function(pbvs_check_includes what prefix allowed)
  foreach(source ${ARGN})
    file(STRINGS ${source} includes REGEX "^#include \"${prefix}[a-z_]+[/.]")
    foreach(line ${includes})
      if(line MATCHES "^#include \"${prefix}([a-z_]+)/")
        set(used ${CMAKE_MATCH_1})
      else()
        set(used ".")
      endif()
      list(FIND allowed ${used} found)
      if(found EQUAL -1)
        file(RELATIVE_PATH where ${PROJECT_SOURCE_DIR} ${source})
        message(FATAL_ERROR "${where}: ${line}: ${what} may include only ${allowed} "
                            "(lib/CMakeLists.txt; docs/DESIGN.md \"Layout\")")
      endif()
    endforeach()
  endforeach()
endfunction()

# Inside a folder: the sources of `sub` ("." for the folder's own files) may include only the
# subfolders in `allowed` of it ("." for the folder's own headers).
function(pbvs_check_sublayer folder sub allowed)
  if(sub STREQUAL ".")
    file(GLOB sources ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  else()
    file(GLOB_RECURSE sources ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${sub}/*.h
         ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${sub}/*.cpp)
  endif()
  pbvs_check_includes("${folder}/${sub}" "${folder}/" "${allowed}" ${sources})
endfunction()

# pbvs_add_folder(NAME DEPS folder... [LIBS target...] [PUBLIC_LIBS target...])
function(pbvs_add_folder name)
  cmake_parse_arguments(ARG "" "" "DEPS;LIBS;PUBLIC_LIBS" ${ARGN})
  # Its DEPS, itself, and the generated LCM types (pbvs/...).
  file(GLOB_RECURSE checked CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.h
       ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  pbvs_check_includes("lib/${name}" "" "${ARG_DEPS};${name};pbvs" ${checked})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(pbvs_${name}_lib STATIC ${sources})
  target_include_directories(pbvs_${name}_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  set(deps "")
  foreach(dep ${ARG_DEPS})
    list(APPEND deps pbvs_${dep}_lib)
  endforeach()
  target_link_libraries(pbvs_${name}_lib PUBLIC Eigen3::Eigen pbvs_lcm_types ${deps} ${ARG_PUBLIC_LIBS}
                        PRIVATE ${ARG_LIBS})
  target_compile_definitions(pbvs_${name}_lib PRIVATE PBVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(PBVS_LIB_FOLDERS ${PBVS_LIB_FOLDERS} ${name} CACHE INTERNAL "")
endfunction()

set(PBVS_VISP ${VISP_LIBRARIES})
set(PBVS_OPENCV ${OpenCV_LIBS})

# Bottom to top.
pbvs_add_folder(geometry LIBS ${PBVS_VISP})
pbvs_add_folder(camera DEPS geometry)
pbvs_add_folder(robot DEPS geometry)
pbvs_add_folder(target DEPS geometry)
pbvs_add_folder(estimation DEPS geometry camera target LIBS ${PBVS_OPENCV})
# estimation/: core/ (filters, measurement models) below init/ (the starts) below the folder's
# own files (the interface, the shared options, the decoupled EKF) below baselines/.
pbvs_check_sublayer(estimation core "core")
pbvs_check_sublayer(estimation init "core;init")
pbvs_check_sublayer(estimation . "core;init;.")
pbvs_add_folder(lcm_bridge DEPS geometry)
pbvs_add_folder(bus DEPS lcm_bridge LIBS OpenSSL::Crypto)
pbvs_add_folder(config DEPS geometry camera robot target estimation bus
                LIBS yaml-cpp ${PBVS_VISP})
pbvs_add_folder(runtime DEPS bus config PUBLIC_LIBS PkgConfig::LCM)
pbvs_add_folder(metrics DEPS geometry target)
pbvs_add_folder(analysis DEPS geometry camera target estimation)
pbvs_add_folder(tracking DEPS bus config lcm_bridge runtime LIBS ${PBVS_VISP})
pbvs_add_folder(control DEPS geometry camera robot bus config lcm_bridge runtime LIBS ${PBVS_VISP})
pbvs_add_folder(estimator_node
                DEPS geometry camera robot target estimation analysis bus config lcm_bridge runtime)
pbvs_add_folder(robot_driver DEPS robot bus config lcm_bridge runtime)
pbvs_add_folder(camera_driver DEPS camera bus config lcm_bridge LIBS ${PBVS_VISP} ${PBVS_OPENCV})
pbvs_add_folder(calibration DEPS geometry camera robot lcm_bridge LIBS ${PBVS_VISP} ${PBVS_OPENCV})
pbvs_add_folder(viewer DEPS camera lcm_bridge LIBS ${PBVS_OPENCV})
pbvs_add_folder(evaluation DEPS geometry target bus lcm_bridge metrics LIBS OpenSSL::Crypto)
pbvs_add_folder(monitor DEPS geometry bus lcm_bridge metrics)
pbvs_add_folder(experiment DEPS geometry camera robot target estimation config metrics analysis)

# Every folder at once, for the tests and the benchmarks.
add_library(pbvs INTERFACE)
foreach(folder ${PBVS_LIB_FOLDERS})
  target_link_libraries(pbvs INTERFACE pbvs_${folder}_lib)
endforeach()

# Links `target` with the folders its `source` includes (and what they need): a process's
# main links only what it uses.
function(pbvs_link_used_folders target source)
  file(STRINGS ${source} includes REGEX "^#include \"[a-z_]+/")
  set(used "")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include \"([a-z_]+)/.*" "\\1" folder "${line}")
    if(folder STREQUAL "sim")
      list(APPEND used pbvs_sim)
    elseif(TARGET pbvs_${folder}_lib AND NOT folder STREQUAL "sim")
      list(APPEND used pbvs_${folder}_lib)
    endif()
  endforeach()
  list(REMOVE_DUPLICATES used)
  target_link_libraries(${target} PRIVATE ${used})
endfunction()
