# The processes of a run (MPI ranks or one process); the only target that sees MPI. Built when
# CMake finds MPI (Debian: libopenmpi-dev); without it, a stand-in keeps every command working
# as one process.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  safevln_module(cluster SOURCES cluster.cc DEPS safevln_core PRIVATE_DEPS MPI::MPI_CXX)
  target_compile_definitions(safevln_cluster PUBLIC SAFEVLN_WITH_MPI=1)
else()
  message(STATUS "safevln_cluster: MPI not found, every run is one process")
  safevln_module(cluster SOURCES single_process.cc DEPS safevln_core)
endif()
