# One thin main per program; each wires libraries together and nothing more.
foreach(program wtim wtim-vehicle wtim-node wtim-plant)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${program}/CMakeLists.txt")
    add_subdirectory(${program})
  endif()
endforeach()
