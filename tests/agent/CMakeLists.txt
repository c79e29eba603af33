safevln_test(heatmap_test SOURCES heatmap_test.cc DEPS safevln_agent)
safevln_test(jps_navigator_test SOURCES jps_navigator_test.cc DEPS safevln_agent)
safevln_test(topo_graph_test SOURCES topo_graph_test.cc DEPS safevln_agent)
safevln_test(agent_controller_test SOURCES controller_test.cc DEPS safevln_agent)
safevln_test(etpnav_agent_test SOURCES etpnav_agent_test.cc DEPS safevln_agent safevln_scene)
safevln_test(etpnav_house_test SOURCES etpnav_house_test.cc DEPS safevln_agent safevln_scene
  LABELS slow)
safevln_test(agent_run_stats_test SOURCES run_stats_test.cc DEPS safevln_eval safevln_scene)
safevln_test(waypoint_planner_test SOURCES waypoint_planner_test.cc DEPS safevln_agent)
