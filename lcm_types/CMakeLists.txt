# Generates the C++ headers, a Java jar (for lcm-spy) and Python classes (for reading logs,
# tools/pbvs_log.py) from every .lcm file here.
file(GLOB PBVS_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
find_program(LCM_GEN lcm-gen REQUIRED)

set(cpp_out ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(java_out ${CMAKE_CURRENT_BINARY_DIR}/java)
set(python_out ${CMAKE_CURRENT_BINARY_DIR}/python)
set(cpp_headers)
set(java_sources)
set(python_modules ${python_out}/pbvs/__init__.py)
foreach(lcm_file ${PBVS_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND cpp_headers ${cpp_out}/pbvs/${type_name}.hpp)
  list(APPEND java_sources ${java_out}/pbvs/${type_name}.java)
  list(APPEND python_modules ${python_out}/pbvs/${type_name}.py)
endforeach()

# --cpp-std=c++11 makes the message constants `static constexpr` (implicitly inline in C++17);
# the default `static const` members have no definition, so ODR-using one (binding it to a
# const reference, as EXPECT_EQ does) fails to link.
add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_out}
  COMMAND ${LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${cpp_out} ${PBVS_LCM_FILES}
  DEPENDS ${PBVS_LCM_FILES}
  COMMENT "lcm-gen: C++ types")
add_custom_target(pbvs_lcm_cpp_gen DEPENDS ${cpp_headers})
add_library(pbvs_lcm_types INTERFACE)
add_dependencies(pbvs_lcm_types pbvs_lcm_cpp_gen)
target_include_directories(pbvs_lcm_types INTERFACE ${cpp_out})
target_link_libraries(pbvs_lcm_types INTERFACE PkgConfig::LCM)

# The Python classes (package pbvs under build/lcm_types/python): each type's decode(), which
# tools/pbvs_log.py uses to read a run's log into arrays.
add_custom_command(
  OUTPUT ${python_modules}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${python_out}
  COMMAND ${LCM_GEN} --python --ppath ${python_out} ${PBVS_LCM_FILES}
  DEPENDS ${PBVS_LCM_FILES}
  COMMENT "lcm-gen: Python types")
add_custom_target(pbvs_lcm_python ALL DEPENDS ${python_modules})

# The Java jar lets lcm-spy decode every project type.
set(LCM_JAR /usr/share/java/lcm.jar)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND EXISTS ${LCM_JAR})
  set(types_jar ${CMAKE_BINARY_DIR}/share/java/pbvs_lcm_types.jar)
  add_custom_command(
    OUTPUT ${types_jar}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${java_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${java_out}/classes
    COMMAND ${LCM_GEN} --java --jpath ${java_out} ${PBVS_LCM_FILES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${java_out}/classes ${java_sources}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/java
    COMMAND ${Java_JAR_EXECUTABLE} cf ${types_jar} -C ${java_out}/classes .
    DEPENDS ${PBVS_LCM_FILES}
    COMMENT "lcm-gen + javac: ${types_jar}")
  add_custom_target(pbvs_lcm_java ALL DEPENDS ${types_jar})
  # lcm-spy's charts (jchart2d, not in Debian) from Maven Central, at build time while there
  # is a network: sim/spy.sh may run inside a namespace that has none. Present, it is not
  # fetched again; unreachable, the build goes on and spy.sh says what is missing.
  add_custom_target(pbvs_jchart2d ALL
    COMMAND sh -c "'${PROJECT_SOURCE_DIR}/scripts/fetch_jchart2d.sh' '${CMAKE_BINARY_DIR}/share/java' >/dev/null || echo 'WARNING: jchart2d not fetched: sim/spy.sh will not start until scripts/fetch_jchart2d.sh ${CMAKE_BINARY_DIR}/share/java succeeds'"
    COMMENT "jchart2d for lcm-spy (Maven Central, once)")
else()
  message(WARNING "javac/jar or ${LCM_JAR} not found: the lcm-spy types jar is not built")
endif()
