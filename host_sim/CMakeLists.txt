# Host simulator: plant, scenarios, reference controller, wmm-sim (issue 3).
# (owner: simulator work) -- targets below.

# Processor-in-the-loop bridge, its own folder and owner (issue 4).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pil/CMakeLists.txt)
  add_subdirectory(pil)
endif()
