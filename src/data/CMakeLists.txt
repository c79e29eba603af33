safevln_module(data
  SOURCES vocab.cc tokenizer.cc episode.cc schema.cc ground_truth.cc nav_graph.cc data_check.cc
          py_json.cc instruction_swap.cc language_stats.cc
          instruction_grounding.cc
          scene_semantics.cc nav_graph_builder.cc instructions_describe.cc instructions_text.cc
          instructions_r2r.cc benchmark_house.cc benchmark_records.cc benchmark.cc point_goal_episodes.cc episode_placement.cc scene_shards.cc
  DEPS safevln_core safevln_scene safevln_navmesh safevln_render safevln_sim)
