# Pictures (Cairo): maps, difference maps, charts.
tinopt_layer(render
  FILES render.cpp render_cairo.cpp render_chart.cpp render_difference.cpp render_map.cpp
  PUBLIC tinopt_core tinopt_contour
  PRIVATE tinopt_io PkgConfig::CAIRO)
