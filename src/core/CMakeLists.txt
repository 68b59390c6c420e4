tandem_module(core SOURCES rotation.cpp chi2.cpp DEPS Eigen3::Eigen Threads::Threads)
