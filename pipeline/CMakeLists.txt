# The pipeline runner: library rodbead_pipeline (workflow parsing and validation, cache keys, the
# SQLite index and event log, the executor, and one source file per command), and the `rodbead`
# executable, the front door that dispatches each verb to the engine (core/cli) or to the pipeline.
find_package(Threads REQUIRED)
add_library(rodbead_pipeline STATIC
  sha256.cpp sqlite.cpp process.cpp workflow.cpp workflow_check.cpp executables.cpp
  cache_key.cpp index.cpp plan.cpp executor.cpp command_support.cpp
  cmd_run.cpp cmd_status.cpp cmd_audit.cpp cmd_log.cpp cmd_gc.cpp)
target_include_directories(rodbead_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rodbead_pipeline SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(rodbead_pipeline
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE rodbead_buildinfo SQLite::SQLite3 OpenSSL::Crypto ${HDF5_C_LIBRARIES} Threads::Threads)


add_executable(rodbead rodbead_main.cpp)
target_link_libraries(rodbead PRIVATE rodbead_cli rodbead_pipeline)
