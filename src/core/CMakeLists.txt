# Value types and the geometry core: no I/O libraries. CGAL only behind predicates.cpp (exact fallback).
tinopt_layer(core
  FILES duplicates.cpp energy.cpp exact_sum.cpp grid_outline.cpp huge_pages.cpp memory_available.cpp number_list.cpp predicates.cpp progress.cpp rasterize.cpp reorder.cpp spill.cpp tin.cpp tin_diff.cpp
        tin_sample.cpp tin_stats.cpp validate.cpp
  PUBLIC Threads::Threads
  PRIVATE CGAL::CGAL)
