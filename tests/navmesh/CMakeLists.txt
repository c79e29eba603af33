safevln_test(navmesh_test SOURCES navmesh_test.cc navmesh_io_test.cc navmesh_obstacle_test.cc
             DEPS safevln_navmesh)
