tandem_module(geodesy SOURCES antenna.cpp earth.cpp gravity.cpp DEPS tandem::core)
target_link_libraries(tandem_geodesy PRIVATE ${TANDEM_GEOGRAPHICLIB})
