#include "classifiers/dual_coordinate_descent.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace centrist::classifiers {

BinaryProblem binary_problem(const BinaryTask& task, const std::vector<int>& labels, double C,
                             const std::vector<double>& class_weight) {
  BinaryProblem p;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (task.negative >= 0 && l != task.positive && l != task.negative) continue;
    p.subset.push_back(static_cast<int>(i));
    p.y.push_back(l == task.positive ? 1 : -1);
    p.C.push_back(C * class_weight[static_cast<std::size_t>(l)]);
  }
  return p;
}

std::vector<LinearDcdResult> solve_binary_tasks(
    const std::vector<BinaryTask>& tasks, const std::vector<int>& labels, double C,
    const std::vector<double>& class_weight, ProgressTask& progress,
    const std::function<LinearDcdResult(std::size_t task, const BinaryProblem& problem)>& solve) {
  std::vector<LinearDcdResult> results(tasks.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t t = r.begin(); t < r.end(); ++t) {
      results[t] = solve(t, binary_problem(tasks[t], labels, C, class_weight));
      progress.advance();
    }
  });
  return results;
}

}  // namespace centrist::classifiers
