tandem_module(smoother SOURCES node_schedule.cpp chain_graph.cpp chain_gnss.cpp chain_solve.cpp chain_linearize.cpp output.cpp batch.cpp batch_covariance.cpp batch_initial.cpp
              chain_predict.cpp chain_zupt.cpp sliding_window.cpp lagged_rows.cpp window_heading.cpp cached_cost.cpp
              DEPS tandem::factors tandem::ekf)
