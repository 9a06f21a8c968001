# The simulator (issue 3) builds on the estimator's data model. Until its sources land this is an
# interface target so that tools and tests can already name it and the dependency direction is fixed.
add_library(sim INTERFACE)
target_link_libraries(sim INTERFACE estimator)
