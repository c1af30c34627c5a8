add_library(reyes_coordinator_lib STATIC
  job_manager.cpp
  job_manager_makes.cpp
  make_graph.cpp
  bucket_cost.cpp
  job_store.cpp
  data_dir_guard.cpp
  scene_analysis.cpp
  scene_analyzer.cpp
  job_analysis.cpp
  analysis_child.cpp
  frame_summary.cpp
  frame_writer.cpp
  tile_store.cpp
  pass_graph.cpp
  coordinator_service.cpp
  monitor.cpp
  monitor_page.cpp
  job_pages.cpp
  client_text.cpp
  coordinator.cpp)
target_link_libraries(reyes_coordinator_lib PUBLIC reyes_core reyes_proto reyes_net SQLite::SQLite3)

add_executable(reyes-coordinator main.cpp)
target_link_libraries(reyes-coordinator PRIVATE reyes_coordinator_lib CLI11::CLI11)
