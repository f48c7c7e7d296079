# util/: the utility layer under every module (rtg_util.h): allocator,
# clock and median, parallel-for, process pool, atomic outputs, JSON writer.
add_library(rtg_util STATIC alloc.c util.c par.c proc.c mpi.c out.c json.c)
target_include_directories(rtg_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtg_util PUBLIC Threads::Threads m)
# rtg batch over MPI ranks (mpirun -n N rtg batch ...): Debian's OpenMPI
option(RTG_MPI "Build rtg batch with MPI (mpirun -n N rtg batch ...)" OFF)
if(RTG_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_compile_definitions(rtg_util PRIVATE RTG_MPI)
  target_link_libraries(rtg_util PUBLIC MPI::MPI_C)
endif()
option(RTG_FAULT_INJECTION "Let RTG_FAIL_ALLOC=N fail the Nth allocation (tests)" OFF)
if(RTG_FAULT_INJECTION)
  target_compile_definitions(rtg_util PRIVATE RTG_FAULT_INJECTION)
endif()
