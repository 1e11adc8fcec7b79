# The C++ side of the Python bindings' predict benchmark (bench_predict.py
# runs it beside the module). Built without Python: it only uses the model API.
centrist_add_benchmark(bench_python_predict bench_python_predict.cpp
  LIBS centrist::pipeline centrist::bench_compare nlohmann_json::nlohmann_json)
