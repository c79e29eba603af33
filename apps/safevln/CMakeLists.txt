find_package(CLI11 REQUIRED)
file(GLOB SAFEVLN_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_executable(safevln main.cc run_manifest.cc agent_choice.cc flag_checks.cc train_inputs.cc
                       experiment_run.cc paper_experiments.cc preset.cc
                       ${SAFEVLN_CMD_SOURCES})
target_compile_options(safevln PRIVATE ${SAFEVLN_WARNINGS})
target_link_libraries(safevln PRIVATE CLI11::CLI11)
foreach(m ${SAFEVLN_MODULES})
  if(TARGET safevln_${m})
    target_link_libraries(safevln PRIVATE safevln_${m})
  endif()
endforeach()
set_target_properties(safevln PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The manifests' git_commit is the commit of this checkout, wherever the binary is run from.
set_property(SOURCE run_manifest.cc APPEND PROPERTY COMPILE_DEFINITIONS
             SAFEVLN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The CLI never links LibTorch: safevln_nn loads libsafevln_nn_torch.so when a command first
# creates or loads a model, so build it with the CLI.
if(TARGET safevln_nn_torch)
  add_dependencies(safevln safevln_nn_torch)
endif()

# Installed layout: bin/safevln, lib/libsafevln_nn.so, lib/libsafevln_nn_torch.so (found beside
# libsafevln_nn.so at run time).
set_target_properties(safevln PROPERTIES INSTALL_RPATH "$ORIGIN/../lib")
install(TARGETS safevln RUNTIME DESTINATION bin)
if(TARGET safevln_nn)
  install(TARGETS safevln_nn LIBRARY DESTINATION lib)
endif()
if(TARGET safevln_nn_torch)
  install(TARGETS safevln_nn_torch LIBRARY DESTINATION lib)
endif()
