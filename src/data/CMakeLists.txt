safevln_module(data
  SOURCES vocab.cc tokenizer.cc episode.cc schema.cc ground_truth.cc nav_graph.cc data_check.cc
          py_json.cc
  DEPS safevln_core)
