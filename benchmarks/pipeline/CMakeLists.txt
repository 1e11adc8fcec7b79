# Whole-pipeline programs: robustness of a trained model to the size of its inputs.
centrist_add_benchmark(robustness robustness.cpp LIBS centrist::pipeline)
# The scale benchmark (scale_benchmark.sh): the augmented 15-scene generator
# and the log-log chart of its results.
centrist_add_benchmark(scale_dataset scale_dataset.cpp LIBS centrist::core TBB::tbb)
centrist_add_benchmark(scale_chart scale_chart.cpp LIBS centrist::core)
