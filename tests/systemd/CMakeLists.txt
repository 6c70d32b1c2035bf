# The unit (systemd-analyze verify / security) and the install tree and .deb.
saloam_add_test(test_systemd_unit SOURCES test_systemd_unit.cpp DEPENDS saloamd TIMEOUT 60)

# The install tree holds every tool (tools/*/ is configured before tests/): build them all first.
set(_installed_executables saloamd)
file(GLOB _tool_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/tools/*)
foreach(_dir ${_tool_dirs})
  if(EXISTS ${_dir}/CMakeLists.txt)
    get_property(_targets DIRECTORY ${_dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(_target ${_targets})
      get_target_property(_type ${_target} TYPE)
      if(_type STREQUAL "EXECUTABLE")
        list(APPEND _installed_executables ${_target})
      endif()
    endforeach()
  endif()
endforeach()
saloam_add_test(test_install_package SOURCES test_install_package.cpp TIMEOUT 300 DEPENDS ${_installed_executables})
