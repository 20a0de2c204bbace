# Coordinate reference systems (GDAL's OGRSpatialReference) and metric frames (GeographicLib).
tinopt_layer(crs
  FILES crs.cpp frame.cpp gdal_util.cpp geodesic.cpp las_crs.cpp metric_frame.cpp
  PUBLIC tinopt_core
  PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES})
target_include_directories(tinopt_crs PRIVATE ${GeographicLib_INCLUDE_DIRS})
