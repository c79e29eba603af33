find_package(embree 3 REQUIRED)
safevln_module(render
  SOURCES ray_scene.cc camera.cc parallel.cc render.cc panorama.cc panorama_io.cc
  DEPS safevln_core safevln_scene Threads::Threads
  PRIVATE_DEPS embree)
