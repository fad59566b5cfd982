include(${CMAKE_CURRENT_LIST_DIR}/voxshellTargets.cmake)
