# Each bench/<module>/ folder builds one Google Benchmark program <module>_bench from its .cpp files.
foreach(module core autograd models losses render data train eval)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(sources)
    add_executable(${module}_bench ${sources})
    target_link_libraries(${module}_bench PRIVATE sixpack_${module} benchmark::benchmark)
  endif()
endforeach()
# The models benchmark times a whole training step (losses included) on the tests' synthetic pair.
if(TARGET models_bench)
  target_link_libraries(models_bench PRIVATE sixpack_losses)
  target_sources(models_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/losses/pair_testing.cpp)
endif()
