# Readers and writers: point files, TIN formats, vector and raster outputs, atomic files.
tinopt_layer(io
  FILES atomic_file.cpp cleanup.cpp constraint_reader.cpp geotiff_writer.cpp landxml.cpp las_reader.cpp obj.cpp off.cpp
        ogr_dataset.cpp ogr_layer.cpp ogr_reader.cpp output_dir.cpp ply.cpp point_reader.cpp raster_reader.cpp
        text_reader.cpp tin_io.cpp
        vector_writer.cpp
  PUBLIC tinopt_core tinopt_contour tinopt_crs
  PRIVATE GDAL::GDAL)

# The LAZ decoder (io/laz/): a library of its own that needs only the standard library and core/error.h.
add_subdirectory(laz)
target_link_libraries(tinopt_io PRIVATE tinopt_laz)  # las_reader.cpp decodes LAZ
