# Whole-pipeline programs: robustness of a trained model to the size of its inputs.
centrist_add_benchmark(robustness robustness.cpp LIBS centrist::pipeline)
