# The stages the commands share, and `tinopt run`.
tinopt_layer(pipeline
  FILES contour_frame.cpp run_pipeline.cpp stages.cpp tile_files.cpp tile_lines.cpp tile_share.cpp tile_merge.cpp tile_plan.cpp tile_run.cpp tiles_slurm.cpp
  PUBLIC tinopt_core tinopt_optimize tinopt_triangulate tinopt_contour tinopt_crs tinopt_io tinopt_render
         tinopt_report nlohmann_json::nlohmann_json)
