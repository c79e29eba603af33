safevln_module(core
  SOURCES error.cc rng.cc math.cc file_io.cc image.cc progress.cc output_path.cc point_index.cc
          printable.cc rank_group.cc sha256.cc json_diff.cc png_chunks.cc canvas.cc apng.cc ticks.cc median.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS ZLIB::ZLIB PkgConfig::STB)
