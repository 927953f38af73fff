# A whole training in one process (the job coordinator and local islands) and a run's outputs: best.json,
# history.csv, summary.json, masks/, overlays/, overview.png and export/. `cgpip train`, `cgpip results`,
# `cgpip apply` and the result benches share it.
add_library(cgpip_training src/run_training.cpp src/training_report.cpp src/write_report.cpp src/detections.cpp src/vote_jobs.cpp)
target_include_directories(cgpip_training PUBLIC include)
target_link_libraries(cgpip_training PUBLIC cgpip_server cgpip_codegen nlohmann_json::nlohmann_json)
