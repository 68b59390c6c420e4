tandem_module(eval SOURCES trajectory_error.cpp outages.cpp estimate.cpp metrics.cpp outage_study.cpp kml.cpp
              report.cpp json_text.cpp gnss_track.cpp DEPS tandem::geodesy)
