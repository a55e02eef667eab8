# The `rodbead` executable: the front door that dispatches each verb to the engine (core/cli) or
# to the pipeline runner.
add_executable(rodbead rodbead_main.cpp)
target_link_libraries(rodbead PRIVATE rodbead_cli)
