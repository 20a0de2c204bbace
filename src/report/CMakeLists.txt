# report.json pieces and the HTML page.
tinopt_layer(report
  FILES base64.cpp report_html.cpp stats_json.cpp
  PUBLIC tinopt_core tinopt_optimize tinopt_crs nlohmann_json::nlohmann_json)
