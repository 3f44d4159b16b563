# Generates the C++ headers and a Java jar (for lcm-spy) from every .lcm file here.
file(GLOB PBVS_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
find_program(LCM_GEN lcm-gen REQUIRED)

set(cpp_out ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(java_out ${CMAKE_CURRENT_BINARY_DIR}/java)
set(cpp_headers)
set(java_sources)
foreach(lcm_file ${PBVS_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND cpp_headers ${cpp_out}/pbvs/${type_name}.hpp)
  list(APPEND java_sources ${java_out}/pbvs/${type_name}.java)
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
else()
  message(WARNING "javac/jar or ${LCM_JAR} not found: the lcm-spy types jar is not built")
endif()
